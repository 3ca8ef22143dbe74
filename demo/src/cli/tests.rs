use super::*;

fn args(s: &str) -> Result<Args, UsageError> {
    parse(s.split_whitespace().map(OsString::from))
}

fn err(s: &str) -> String {
    args(s).unwrap_err().0
}

#[test]
fn defaults_and_flags() {
    let a = args("").unwrap();
    assert_eq!(a, Args::default());
    assert_eq!((a.width, a.height, a.tick_rate), (1280, 720, 60.0));
    let a = args("-w 640 -h 360 --tick-rate 120 --effects shadows,bloom --headless --frames 3").unwrap();
    assert_eq!((a.width, a.height, a.tick_rate, a.frames), (640, 360, 120.0, Some(3)));
    assert_eq!(a.effects, [Effect::from_name("shadows").unwrap(), Effect::from_name("bloom").unwrap()]);
    assert_eq!(args("--aa fxaa").unwrap().aa, Aa::from_name("fxaa"));
    assert_eq!(args("--aa none").unwrap().aa, Some(Aa::NONE));
    assert_eq!(args("bench --scene spheres --json x.json").unwrap().mode, Mode::Bench);
    assert_eq!(args("-w 64 bench").unwrap().mode, Mode::Bench);
    assert_eq!(args("soak --frames 10").unwrap().mode, Mode::Soak);
    // The thesis's spellings.
    assert_eq!(args("-tick_rate 30").unwrap().tick_rate, 30.0);
    assert_eq!(args("--width=320 -h180").unwrap().height, 180);
    assert!(args("--help").unwrap().help);
    assert!(a.static_shadows, "shadow caching is the default");
    assert!(!args("--dynamic-shadows").unwrap().static_shadows);
    assert!(args("--dynamic-shadows --static-shadows").unwrap().static_shadows);
    assert!(!args("").unwrap().effects_given && args("--effects none").unwrap().effects_given);
    assert!(args("bench --only-selected").unwrap().only_selected);
    assert_eq!((args("").unwrap().lod, args("--lod 0").unwrap().lod), (None, Some(0.0)));
}

#[test]
fn typed_values() {
    let a = args("--preset ULTRA --tonemap agx --gamma 2.2 --timing sync --debug hud,tbn --scene cube").unwrap();
    assert_eq!(a.preset, PresetName::Ultra);
    assert_eq!(a.tonemap, Some(ToneMapper::Agx));
    assert_eq!(a.gamma, Gamma::Power(2.2));
    assert_eq!(a.timing, Timing::Sync);
    assert_eq!(a.debug, [DebugView::Hud, DebugView::Tbn]);
    assert_eq!(a.scene, SceneName::Cube);
    assert_eq!(args("--effects none").unwrap().effects, []);
    assert_eq!(args("--effects all").unwrap().effects, all_effects());
    assert_eq!(args("--camera 1,2,3,90,-10").unwrap().camera, Some([1.0, 2.0, 3.0, 90.0, -10.0]));
}

#[test]
fn every_name_round_trips_and_is_in_help() {
    fn check<T: Named + std::fmt::Debug>(help: &str) {
        for &(n, v) in T::NAMES {
            assert_eq!(T::from_name(n), Some(v), "{n}");
            assert_eq!(v.name(), n);
            assert!(help.contains(n), "--help does not list {} '{n}'", T::WHAT);
        }
    }
    let h = help();
    check::<SceneName>(&h);
    check::<PresetName>(&h);
    check::<ToneMapper>(&h);
    for e in Effect::every() {
        assert_eq!(Effect::from_name(e.name()), Some(e));
        assert!(h.contains(e.name()), "--help does not list effect '{}'", e.name());
    }
    for a in Aa::every() {
        assert_eq!(Aa::from_name(&a.name()), Some(a));
        assert!(h.contains(&a.name()), "--help does not list anti-aliasing method '{}'", a.name());
    }
    check::<DebugView>(&h);
    check::<Timing>(&h);
}

#[test]
fn every_feature_view_is_a_debug_name_and_needs_its_feature() {
    let views: Vec<(usize, &str)> = feature_views().collect();
    assert!(!views.is_empty(), "no scene feature declares a debug view");
    let debug_line = help().lines().find(|l| l.contains("--debug <LIST>")).unwrap().to_owned();
    for (i, name) in views {
        assert!(debug_line.contains(name), "--help's --debug does not list '{name}': {debug_line}");
        let a = args(&format!("--effects {name} --debug hud,{name}")).unwrap();
        assert_eq!((a.debug, a.debug_feature), (vec![DebugView::Hud], Some(i)));
        let e = err(&format!("--effects none --debug {name}"));
        assert!(e.contains(name) && e.contains("--effects"), "{e}");
    }
    assert!(err("--debug nosuchview").contains("nosuchview"));
}

#[test]
fn bad_values_name_the_input_and_the_cause() {
    let cases = [
        ("-w 0", "--width '0': must be within 1..=16384"),
        ("-h 100000", "--height '100000': must be within 1..=16384"),
        ("-w -5", "--width '-5': not a number"),
        ("--exposure nan", "--exposure 'nan': must be a finite number > 0"),
        ("--exposure -1", "--exposure '-1': must be a finite number > 0"),
        ("--lod 20", "--lod '20': must be within 0..=16 pixels (0: full detail)"),
        ("--lod nan", "--lod 'nan': must be within 0..=16 pixels (0: full detail)"),
        ("--gamma 0", "--gamma '0': expected srgb or a number in 1..=3"),
        ("--gamma -2", "--gamma '-2': expected srgb or a number in 1..=3"),
        ("--camera 1,2,3", "--camera '1,2,3': expected 5 numbers x,y,z,yaw,pitch, got 3"),
        ("--camera 1,2,nan,4,5", "--camera '1,2,nan,4,5': 'nan' is not a finite number"),
        ("--tick-rate 0", "--tick-rate '0': must be within (0, 10000] Hz"),
        ("--tick-rate nan", "--tick-rate 'nan': must be within (0, 10000] Hz"),
        ("--scene moon", "--scene 'moon': unknown scene, expected default, spheres, cube, furnace or lights"),
        ("--preset extreme", "--preset 'extreme': unknown preset, expected low, medium, high or ultra"),
        ("--tonemap filmic", "--tonemap 'filmic': unknown tone mapper, expected exposure, reinhard, aces, agx"),
        ("--effects fog", "--effects 'fog': unknown effect, expected normal-maps"),
        (
            "--aa msaa16",
            "--aa 'msaa16': unknown anti-aliasing method, expected none, fxaa, smaa, taa, msaa2, msaa4, msaa8",
        ),
        ("--debug x", "--debug 'x': unknown debug view"),
        ("--timing later", "--timing 'later': unknown timing mode"),
        ("--frames 0", "--frames '0': must be at least 1"),
        ("soak", "soak: --frames <N> is required"),
        ("--frobnicate", "invalid option '--frobnicate'"),
        ("-w", "--width needs a value"),
        ("stray", "unexpected argument 'stray'"),
        ("--environment moon.png", "--environment moon.png: expected sky, none, uniform or a path to a Radiance .hdr"),
        ("--multi-scatter maybe", "--multi-scatter maybe: expected on or off"),
        ("--focus 0", "--focus '0': must be within 0.01..=10000 metres"),
        ("--shutter 400", "--shutter '400': must be within 0..=360 degrees"),
        ("--pan -1", "--pan '-1': must be within 0..=10 metres a frame"),
        ("--ev-compensation 9", "--ev-compensation '9': must be within -8..=8 EV"),
        ("--ev-compensation x", "--ev-compensation 'x': not a number"),
        ("--focus nan", "--focus 'nan': must be within 0.01..=10000 metres"),
        ("--f-stop 0.2", "--f-stop '0.2': must be within 0.5..=64"),
        ("--focal-length 5000", "--focal-length '5000': must be within 1..=1000 mm"),
        ("--focus 0.04 --focal-length 50", "--focus 0.04 m: must be beyond the focal length (50 mm)"),
    ];
    for (input, want) in cases {
        let got = err(input);
        assert!(got.contains(want), "{input}: got '{got}', want '{want}'");
        assert!(!got.contains('\n'), "{input}: more than one line: {got}");
    }
}

#[test]
fn bad_paths_are_usage_errors() {
    let dir = std::env::temp_dir().join(format!("glfx-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let check = |s: String| check_files(&parse(s.split_whitespace().map(OsString::from)).unwrap()).map_err(|e| e.0);
    let d = dir.display();
    assert_eq!(
        check(format!("--model {d}")).unwrap_err(),
        format!("--model {d}: is a folder, expected an .obj, .gltf or .glb file")
    );
    assert_eq!(
        check(format!("--model {d}/no.obj")).unwrap_err(),
        format!("--model {d}/no.obj: no such file or folder")
    );
    let missing = format!("--shader-dir {d}/nope: no such file or folder");
    assert_eq!(check(format!("--shader-dir {d}/nope")).unwrap_err(), missing);
    let nodir = format!("--screenshot {d}/a/b.png: folder {d}/a does not exist");
    assert_eq!(check(format!("--screenshot {d}/a/b.png")).unwrap_err(), nodir);
    assert!(check(format!("--shader-dir {d} --json {d}/x.json")).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}
