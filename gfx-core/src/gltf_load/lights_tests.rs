//! `KHR_lights_punctual` read back: point, spot and directional lights placed through the node
//! hierarchy, the spec's defaults, bad lights warned and clamped or skipped, and a light index
//! past the list an error rather than a panic.

use glam::Vec3;

use super::parse_gltf;
use super::tests::{boxed, parse, Writer};
use crate::Falloff;

const LIGHTS: &str = r#"[
    {"type":"spot","name":"lamp","color":[1.0,0.8,0.6],"intensity":40.0,"range":12.0,
     "spot":{"innerConeAngle":0.2,"outerConeAngle":0.6}},
    {"type":"point","name":"lantern","intensity":5.0},
    {"type":"directional","name":"sun","intensity":3.0},
    {"type":"point","name":"dark","intensity":-2.0},
    {"type":"spot","name":"pin","spot":{"innerConeAngle":0.0,"outerConeAngle":0.0}},
    {"type":"point","name":"nowhere","range":0.0},
    {"type":"directional","name":"second sun"}
]"#;

fn with_lights() -> Writer {
    let mut w = boxed();
    let light = |i: usize| format!(r#""extensions":{{"KHR_lights_punctual":{{"light":{i}}}}}"#);
    // Node 1 is a parent (moved, turned -90° about X, scaled by 2) of node 2, the spot, 3 m up
    // its local Y: the spot ends up at (2, 0, -6), shining down.
    w.nodes_extra = vec![
        r#"{"translation":[2.0,0.0,0.0],"rotation":[-0.70710677,0.0,0.0,0.70710677],"scale":[2.0,2.0,2.0],"children":[2]}"#.into(),
        format!(r#"{{"translation":[0.0,3.0,0.0],{}}}"#, light(0)),
        format!(r#"{{"translation":[0.0,2.0,1.0],{}}}"#, light(1)),
        format!(r#"{{"rotation":[-0.38268343,0.0,0.0,0.9238795],{}}}"#, light(2)),
        format!(r#"{{{}}}"#, light(3)),
        format!(r#"{{{}}}"#, light(4)),
        format!(r#"{{{}}}"#, light(5)),
        format!(r#"{{{}}}"#, light(6)),
    ];
    w.roots = Some(vec![0, 1, 3, 4, 5, 6, 7, 8]);
    w.extra = format!(
        r#","extensionsUsed":["KHR_lights_punctual"],"extensions":{{"KHR_lights_punctual":{{"lights":{LIGHTS}}}}}"#
    );
    w
}

#[test]
fn lights_come_through_the_node_hierarchy_with_the_specs_units() {
    let m = parse(&with_lights().gltf());
    let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
    assert_eq!((m.spot_lights.len(), m.point_lights.len(), m.suns.len()), (2, 1, 2), "{:?}", m.warnings);
    let lamp = &m.spot_lights[0];
    assert!(close(lamp.position, Vec3::new(2.0, 0.0, -6.0)), "{}", lamp.position);
    assert!(close(lamp.direction, Vec3::NEG_Y), "{}", lamp.direction);
    assert_eq!((lamp.intensity, lamp.range, lamp.inner_cone, lamp.outer_cone), (40.0, 12.0, 0.2, 0.6));
    assert_eq!(lamp.color, Vec3::new(1.0, 0.8, 0.6));
    let lantern = &m.point_lights[0];
    assert_eq!((lantern.position, lantern.color), (Vec3::new(0.0, 2.0, 1.0), Vec3::ONE));
    assert_eq!((lantern.intensity, lantern.range, lantern.falloff), (5.0, f32::INFINITY, Falloff::InverseSquare));
    // -Z turned -45° about X: down and forward.
    let sun = m.suns[0];
    assert!(close(sun.direction, Vec3::new(0.0, -1.0, -1.0).normalize()), "{}", sun.direction);
    assert!(!m.warnings.iter().any(|w| w.contains("not supported")), "{:?}", m.warnings);
    // Bad lights: each named, with the file.
    let says = |name: &str, what: &str| {
        m.warnings.iter().any(|w| w.contains("test.gltf") && w.contains(name) && w.contains(what))
    };
    assert!(says("'dark'", "intensity -2"), "{:?}", m.warnings);
    assert!(says("'pin'", "widened"), "{:?}", m.warnings);
    assert!(says("'nowhere'", "range 0"), "{:?}", m.warnings);
    assert!(m.warnings.iter().any(|w| w.contains("one sun")), "{:?}", m.warnings);
    // The scene takes them: the first sun, every point and spot.
    let mut scene = crate::Scene::default();
    scene.add_gltf(m);
    assert_eq!((scene.spot_lights.len(), scene.point_lights.len()), (2, 1));
    assert!(close(scene.sun.unwrap().direction, sun.direction));
    assert!(scene.check_lights().is_empty(), "the loader's lights are already checked");
}

#[test]
fn a_light_index_past_the_list_is_an_error() {
    let mut w = with_lights();
    w.nodes_extra[2] = r#"{"extensions":{"KHR_lights_punctual":{"light":99}}}"#.into();
    let e = parse_gltf(&w.gltf(), std::path::Path::new("bad.gltf")).unwrap_err().to_string();
    assert!(e.contains("bad.gltf") && e.contains("node 3") && e.contains("light 99"), "{e}");
    let mut w = with_lights();
    w.extra = w.extra.replace(r#""spot":{"innerConeAngle":0.2,"outerConeAngle":0.6}"#, r#""x":1"#);
    let e = parse_gltf(&w.gltf(), std::path::Path::new("bad.gltf")).unwrap_err().to_string();
    assert!(e.contains("light 0") && e.contains("spot"), "{e}");
    let mut w = with_lights();
    w.extra = w.extra.replace(r#""type":"point","name":"lantern""#, r#""type":"area","name":"lantern""#);
    let e = parse_gltf(&w.gltf(), std::path::Path::new("bad.gltf")).unwrap_err().to_string();
    assert!(e.contains("light 1") && e.contains("type"), "{e}");
}
