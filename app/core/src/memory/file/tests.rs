//! The memory file's envelope: an exact round trip, truncated and foreign files, duplicate and
//! unnormalised elements.

use super::*;

fn sample() -> SpaceMemory {
    let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
    m.ma.add(Vector3::new(1200.5, -300.25, 0.1)).unwrap();
    m.ta.add(UnitQuaternion::from_euler_angles(0.1, 1.4, -2.0)).unwrap();
    m.mp.add(Vector3::new(0.0, 35.0, 180.0)).unwrap();
    m.speed_percent = 35.0;
    m
}

#[test]
fn text_round_trip_is_exact() {
    let m = sample();
    let back = from_json(&to_json(&m), None).unwrap();
    assert_eq!(back, m);
}

#[test]
fn truncated_and_foreign_files_are_refused_with_a_line() {
    let text = to_json(&sample());
    let truncated = &text[..text.len() / 2];
    let err = from_json(truncated, None).unwrap_err().to_string();
    assert!(err.contains("line") && err.contains("truncated"), "{err}");
    let foreign = text.replace(FORMAT, "something-else");
    let err = from_json(&foreign, None).unwrap_err().to_string();
    assert!(err.starts_with("line 2: not a teleassist memory file"), "{err}");
    let err = from_json("{\"a\": 1}", None).unwrap_err().to_string();
    assert!(err.contains("not a teleassist memory file"), "{err}");
}

#[test]
fn duplicate_and_unnormalised_elements_are_refused_naming_them() {
    let text = to_json(&sample());
    let dup = text.replacen("\"n\": 1,", "\"n\": 0,", 1);
    let err = from_json(&dup, None).unwrap_err().to_string();
    assert!(err.contains("MA00 appears twice"), "{err}");
    let bad_q = text.replacen(
        "\"quaternion_wxyz\": [\n        1.0,",
        "\"quaternion_wxyz\": [\n        3.0,",
        1,
    );
    assert_ne!(bad_q, text);
    let err = from_json(&bad_q, None).unwrap_err().to_string();
    assert!(err.contains("TA00: quaternion_wxyz must be a unit quaternion"), "{err}");
}

#[test]
fn the_arm_a_memory_was_made_with_goes_round_and_a_bad_one_is_refused() {
    let mut m = sample();
    m.made_on = Some(crate::robot::ArmIdentity { name: "kuka_kr16_2".into(), geometry: 0xfeed });
    let text = to_json(&m);
    assert!(text.contains("\"geometry\": \"000000000000feed\""), "{text}");
    assert_eq!(from_json(&text, None).unwrap(), m);
    // A version 2 file has none; one that gives an arm must be version 3.
    let old = to_json(&sample()).replace("\"version\": 3", "\"version\": 2");
    assert_eq!(from_json(&old, None).unwrap().made_on, None);
    let early = text.replace("\"version\": 3", "\"version\": 2");
    assert!(from_json(&early, None).unwrap_err().to_string().contains("from version 3"));
    let unnamed = text.replace("\"kuka_kr16_2\"", "\" \"");
    assert!(from_json(&unnamed, None).unwrap_err().to_string().contains("must have a name"));
    let escaped = text.replace("\"kuka_kr16_2\"", "\"kuka\\u001b[2J\"");
    assert!(from_json(&escaped, None).is_err(), "a terminal's escape in the name");
    for hash in ["feed me", "+00000000000feed", "feed"] {
        let bad = text.replace("000000000000feed", hash);
        assert!(from_json(&bad, None).is_err(), "{hash}");
    }
}
