use super::*;

fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn checksum(t: &PbrTextures) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325;
    for img in [&t.albedo, &t.roughness, &t.metallic, &t.normal, &t.height] {
        h = fnv1a(&img.pixels, h);
    }
    h
}

fn maps(t: &PbrTextures) -> [(&'static str, &Image8); 5] {
    [
        ("albedo", &t.albedo),
        ("roughness", &t.roughness),
        ("metallic", &t.metallic),
        ("normal", &t.normal),
        ("height", &t.height),
    ]
}

#[test]
fn texgen_all_and_names() {
    assert_eq!(TextureSet::ALL.len(), 5);
    let names: Vec<_> = TextureSet::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(names, ["bricks", "roof_tiles", "pavement", "steel", "solar_panel"]);
}

#[test]
fn texgen_sizes_and_alpha() {
    for set in TextureSet::ALL {
        let t = generate(set, 16);
        for (name, img) in maps(&t) {
            assert_eq!((img.width, img.height), (16, 16), "{} {name}", set.name());
            assert_eq!(img.pixels.len(), 16 * 16 * 4, "{} {name}", set.name());
            assert!(img.pixels.chunks(4).all(|p| p[3] == 255), "{} {name} alpha", set.name());
        }
        for img in [&t.roughness, &t.metallic, &t.height] {
            assert!(img.pixels.chunks(4).all(|p| p[0] == p[1] && p[1] == p[2]));
        }
    }
}

#[test]
fn texgen_deterministic() {
    for set in TextureSet::ALL {
        assert_eq!(generate(set, 64), generate(set, 64), "{}", set.name());
    }
    let a = checksum(&generate(TextureSet::Bricks, 64));
    let b = checksum(&generate(TextureSet::Bricks, 64));
    assert_eq!(a, b);
}

/// Values computed once from this implementation: a change here means the
/// generated textures changed (on purpose or not).
#[test]
fn texgen_pinned_pixels() {
    let cases = [
        (TextureSet::Bricks, "albedo", 5, 9, [68, 30, 23, 255]),
        (TextureSet::Bricks, "normal", 16, 5, [122, 146, 254, 255]),
        (TextureSet::RoofTiles, "albedo", 40, 21, [121, 57, 33, 255]),
        (TextureSet::RoofTiles, "height", 7, 30, [205, 205, 205, 255]),
        (TextureSet::Pavement, "roughness", 33, 12, [181, 181, 181, 255]),
        (TextureSet::Steel, "albedo", 3, 50, [187, 190, 192, 255]),
        (TextureSet::Steel, "roughness", 60, 1, [78, 78, 78, 255]),
        (TextureSet::SolarPanel, "albedo", 13, 18, [23, 31, 67, 255]),
        (TextureSet::SolarPanel, "normal", 1, 40, [140, 128, 254, 255]),
    ];
    for (set, map, x, y, want) in cases {
        let t = generate(set, 64);
        let img = maps(&t).into_iter().find(|(n, _)| *n == map).unwrap().1;
        assert_eq!(img.pixel(x, y), want, "{} {map} ({x}, {y})", set.name());
    }
}

#[test]
fn texgen_normals_unit_and_outward() {
    let tol = 1.0 / 127.0;
    for set in TextureSet::ALL {
        for size in [64, 128] {
            let t = generate(set, size);
            for p in t.normal.pixels.chunks(4) {
                let n = decode_normal([p[0], p[1], p[2], p[3]]);
                assert!((n.length() - 1.0).abs() <= tol, "{} {n}", set.name());
                assert!(n.z > 0.0, "{} {n}", set.name());
            }
        }
    }
}

/// Sum of absolute steps of channel `c` between each pair of adjacent
/// columns `(x, x + 1 mod w)`, and likewise for rows: index `w - 1` / `h - 1`
/// is the wrap-around seam.
fn column_and_row_steps(img: &Image8, c: usize) -> (Vec<u32>, Vec<u32>) {
    let (w, h) = (img.width, img.height);
    let at = |x: u32, y: u32| img.pixel(x % w, y % h)[c] as i32;
    let cols = (0..w).map(|x| (0..h).map(|y| (at(x + 1, y) - at(x, y)).unsigned_abs()).sum()).collect();
    let rows = (0..h).map(|y| (0..w).map(|x| (at(x, y + 1) - at(x, y)).unsigned_abs()).sum()).collect();
    (cols, rows)
}

#[test]
fn texgen_tiles_seamlessly() {
    // The step across the seam must look like any other step: its largest
    // pixel difference may not exceed the interior's, and (for the designed
    // maps; the normal map follows from the wrapped height) neither may its
    // total along the seam.
    for set in TextureSet::ALL {
        let t = generate(set, 128);
        for (name, img) in [("height", &t.height), ("albedo", &t.albedo), ("normal", &t.normal)] {
            for c in 0..3 {
                let (cols, rows) = column_and_row_steps(img, c);
                let axes: &[(&str, &Vec<u32>)] = if name == "normal" { &[] } else { &[("x", &cols), ("y", &rows)] };
                for &(axis, sums) in axes {
                    let (seam, interior) = sums.split_last().unwrap();
                    let worst = *interior.iter().max().unwrap();
                    assert!(
                        *seam <= worst,
                        "{} {name}[{c}] {axis}: seam total step {seam} > interior max {worst}",
                        set.name()
                    );
                }
                let (w, h) = (img.width, img.height);
                let at = |x: u32, y: u32| img.pixel(x, y)[c] as i32;
                let interior_max = (0..h)
                    .flat_map(|y| (0..w - 1).map(move |x| (x, y)))
                    .map(|(x, y)| (at(x + 1, y) - at(x, y)).abs())
                    .chain((0..w).flat_map(|x| (0..h - 1).map(move |y| (at(x, y + 1) - at(x, y)).abs())))
                    .max()
                    .unwrap();
                let seam_max = (0..h)
                    .map(|y| (at(0, y) - at(w - 1, y)).abs())
                    .chain((0..w).map(|x| (at(x, 0) - at(x, h - 1)).abs()))
                    .max()
                    .unwrap();
                assert!(seam_max <= interior_max, "{} {name}[{c}]: seam {seam_max} > {interior_max}", set.name());
            }
        }
    }
}

#[test]
fn texgen_roughness_metallic_ranges() {
    // (set, roughness range, metallic range), inclusive, linear.
    let table = [
        (TextureSet::Bricks, (0.7, 0.9), (0.0, 0.0)),
        (TextureSet::RoofTiles, (0.55, 0.75), (0.0, 0.0)),
        (TextureSet::Pavement, (0.6, 0.95), (0.0, 0.0)),
        (TextureSet::Steel, (0.25, 0.4), (1.0, 1.0)),
        (TextureSet::SolarPanel, (0.15, 0.6), (0.0, 1.0)),
    ];
    let byte_range = |(lo, hi): (f32, f32)| ((lo * 255.0).floor() as u8, (hi * 255.0).ceil() as u8);
    for (set, rough, metal) in table {
        let t = generate(set, 128);
        let (rlo, rhi) = byte_range(rough);
        let (mlo, mhi) = byte_range(metal);
        for p in t.roughness.pixels.chunks(4) {
            assert!((rlo..=rhi).contains(&p[0]), "{} roughness {}", set.name(), p[0]);
        }
        for p in t.metallic.pixels.chunks(4) {
            assert!((mlo..=mhi).contains(&p[0]), "{} metallic {}", set.name(), p[0]);
        }
    }
}

#[test]
fn texgen_solar_panel_parts() {
    let t = generate(TextureSet::SolarPanel, 512);
    // Frame corner: metallic aluminium.
    assert_eq!(t.metallic.pixel(0, 0)[0], 255);
    let r = t.roughness.pixel(0, 0)[0] as f32 / 255.0;
    assert!((0.34..=0.46).contains(&r), "frame roughness {r}");
    // Inside the first cell, between busbars and fingers: dielectric, smooth, dark blue.
    assert_eq!(t.metallic.pixel(55, 75)[0], 0);
    let r = t.roughness.pixel(55, 75)[0] as f32 / 255.0;
    assert!((0.17..=0.23).contains(&r), "cell roughness {r}");
    let a = t.albedo.pixel(55, 75);
    assert!(a[2] > a[0] && a[2] > a[1] && a[2] < 100, "cell colour {a:?}");
}

#[test]
fn texgen_height_to_normal_flat() {
    for (w, h) in [(1, 1), (2, 2), (3, 5), (8, 8)] {
        let n = height_to_normal(&vec![0.37; (w * h) as usize], w, h, 10.0);
        assert_eq!(n.len(), (w * h) as usize);
        assert!(n.iter().all(|&v| v == Vec3::Z), "{w}x{h}: {n:?}");
    }
}

#[test]
fn texgen_height_to_normal_ramp() {
    let (w, h) = (8u32, 6u32);
    // h = 0.1 * column, strength 2: slope +0.1 per texel towards +x, so
    // n = normalize(-0.2, 0, 1) = (-0.2, 0, 1) / sqrt(1.04).
    let field: Vec<f32> = (0..w * h).map(|i| 0.1 * (i % w) as f32).collect();
    let n = height_to_normal(&field, w, h, 2.0);
    for y in 0..h {
        for x in 1..w - 1 {
            let v = n[(y * w + x) as usize];
            assert!((v - Vec3::new(-0.196_116, 0.0, 0.980_581)).abs().max_element() < 1e-5, "{v}");
        }
    }
    // h = 0.1 * row: rises towards the bottom of the image, i.e. falls
    // towards +Y (up): slope -0.1 towards +y, n = (0, 0.2, 1) / sqrt(1.04).
    let field: Vec<f32> = (0..w * h).map(|i| 0.1 * (i / w) as f32).collect();
    let n = height_to_normal(&field, w, h, 2.0);
    for y in 1..h - 1 {
        for x in 0..w {
            let v = n[(y * w + x) as usize];
            assert!((v - Vec3::new(0.0, 0.196_116, 0.980_581)).abs().max_element() < 1e-5, "{v}");
        }
    }
}

#[test]
fn texgen_height_to_normal_always_finite_unit() {
    let field = [0.0, f32::NAN, f32::INFINITY, -f32::INFINITY, 1e30, -1e30, 0.5, 1.0, 0.0];
    for strength in [1.0, 1e30, f32::NAN, 0.0, -3.0] {
        for v in height_to_normal(&field, 3, 3, strength) {
            assert!(v.is_finite() && (v.length() - 1.0).abs() < 1e-5, "{v} (strength {strength})");
        }
    }
    // Steep but finite slopes still give z > 0.
    let n = height_to_normal(&[0.0, 1e6, 0.0, 1e6], 4, 1, 1e6);
    assert!(n.iter().all(|v| v.z > 0.0 && v.is_finite()), "{n:?}");
}

#[test]
fn texgen_tiny_sizes() {
    for set in TextureSet::ALL {
        for size in [0, 1, 2, 3] {
            let t = generate(set, size);
            for (name, img) in maps(&t) {
                assert_eq!(img.pixels.len(), (size * size * 4) as usize, "{} {name}", set.name());
            }
            for p in t.normal.pixels.chunks(4) {
                let n = decode_normal([p[0], p[1], p[2], p[3]]);
                assert!(n.is_finite() && (n.length() - 1.0).abs() < 1.0 / 127.0 && n.z > 0.0);
            }
        }
        // 1×1 and 2×2 have no slope anywhere (every neighbour is the same
        // texel or symmetric), so the normal is straight up.
        assert_eq!(generate(set, 1).normal.pixel(0, 0), encode_normal(Vec3::Z));
        let t = generate(set, 2);
        assert!(t.normal.pixels.chunks(4).all(|p| p == encode_normal(Vec3::Z)), "{}", set.name());
    }
}

#[test]
fn texgen_encode_decode_normal() {
    assert_eq!(encode_normal(Vec3::Z), [128, 128, 255, 255]);
    assert_eq!(encode_normal(-Vec3::X), [0, 128, 128, 255]);
    assert_eq!(encode_normal(Vec3::Y), [128, 255, 128, 255]);
    let n = Vec3::new(0.3, -0.4, 0.866_025_4).normalize();
    let d = decode_normal(encode_normal(n));
    assert!((d - n).abs().max_element() <= 1.0 / 255.0 + 1e-6, "{d} vs {n}");
}

#[test]
fn texgen_bump_map_matches_analytic() {
    let size = 128;
    let (img, bump) = bump_normal_map(size, 0.02, 2);
    assert_eq!((img.width, img.height, img.pixels.len()), (size, size, (size * size * 4) as usize));
    let mut max_tilt: f32 = 0.0;
    for y in 0..size {
        for x in 0..size {
            let uv = texel_uv(x, y, size, size);
            let exact = bump.normal(uv);
            assert!((exact.length() - 1.0).abs() < 1e-5);
            let d = decode_normal(img.pixel(x, y));
            assert!((d - exact).abs().max_element() <= 1.0 / 255.0 + 1e-5, "({x}, {y}): {d} vs {exact}");
            max_tilt = max_tilt.max(1.0 - exact.z);
        }
    }
    // Steepest slope 0.02·2π·2 ≈ 0.251: the map is not flat.
    assert!(max_tilt > 0.02, "{max_tilt}");
    // Spot check of the sign convention: at uv = (0, 1/8) h rises towards
    // +u (∂h/∂u = A·2πk > 0), so the normal leans towards -x.
    let n = bump.normal(Vec2::new(0.0, 0.125));
    assert!(n.x < -0.2 && n.y.abs() < 1e-4, "{n}");
}

#[test]
fn texgen_height_to_normal_agrees_with_analytic_bump() {
    // Sampling the analytic height at texel centres (row 0 = top) and
    // differentiating with height_to_normal (strength = size, since heights
    // are in texture-width units) must reproduce the analytic normal, which
    // pins height_to_normal's +Y-up convention to the GL uv convention.
    let size = 256;
    let bump = AnalyticBump { amplitude: 0.02, frequency: 2 };
    let field: Vec<f32> = (0..size * size).map(|i| bump.height(texel_uv(i % size, i / size, size, size))).collect();
    let n = height_to_normal(&field, size, size, size as f32);
    let mut worst: f32 = 0.0;
    for y in 0..size {
        for x in 0..size {
            let exact = bump.normal(texel_uv(x, y, size, size));
            worst = worst.max((n[(y * size + x) as usize] - exact).abs().max_element());
        }
    }
    assert!(worst < 0.01, "worst component error {worst}");
}

/// Not a test of speed: `cargo test --release -p glfx-core texgen -- --ignored --nocapture`
/// prints how long all five sets take at 512².
#[test]
#[ignore]
fn texgen_print_generation_time_512() {
    let t0 = std::time::Instant::now();
    let sum: u64 = TextureSet::ALL.iter().map(|&s| checksum(&generate(s, 512))).fold(0, u64::wrapping_add);
    println!("texgen: 5 sets at 512² in {:?} (checksum {sum:016x})", t0.elapsed());
}
