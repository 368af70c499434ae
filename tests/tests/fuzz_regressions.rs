//! Inputs the fuzzer (`fuzz/`, cargo fuzz) found crashes with, kept in
//! `tests/fuzz-regressions/` and replayed through the fuzz target's own path.

use rational_motion::RationalMotion;
use rational_motion_tests::fuzz::replay;

fn dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz-regressions")
}

#[test]
fn every_recorded_crash_input_is_handled() {
    let mut n = 0;
    for entry in std::fs::read_dir(dir()).unwrap() {
        replay(&std::fs::read(entry.unwrap().path()).unwrap());
        n += 1;
    }
    assert!(n >= 1);
}

#[test]
fn a_motion_file_with_a_huge_coefficient_is_refused() {
    let data = std::fs::read(dir().join("motion-file-huge-coefficient.bin")).unwrap();
    let e = RationalMotion::from_json(&String::from_utf8_lossy(&data[1..])).unwrap_err();
    assert!(
        matches!(e, rational_motion::Error::InvalidMotion { segment: 0, .. }),
        "{e:?}"
    );
}
