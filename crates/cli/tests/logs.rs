//! Recorded logs as `fit`'s input: each format read, fitted, sampled and read back; the
//! quaternion order never guessed; repeated times; the messages.

use crate::cli::{p, ratmotion, scratch, stderr};
use rational_motion::Position;
use rational_motion::nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion_cli::logs::{
    EulerSequence, InputFormat, LogError, LogOptions, read_log, read_times, recognise,
};
use std::path::Path;
use std::process::Command;

/// Why `read_log` refuses `text` with the default options.
fn refused(text: &str) -> String {
    read_log(text, &LogOptions::DEFAULT)
        .unwrap_err()
        .to_string()
}

/// Seven timed poses of a smooth motion at uneven times: a helix and a turning rotation.
fn keys() -> Vec<(f64, Vector3<f64>, UnitQuaternion<f64>)> {
    [0.0, 0.4, 1.0, 1.3, 2.1, 2.6, 3.0]
        .into_iter()
        .map(|t: f64| {
            let c = Vector3::new(t.cos(), t.sin(), 0.3 * t);
            let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.4 * t, 0.2 - 0.1 * t, 0.7 * t));
            (t, c, q)
        })
        .collect()
}

/// The largest distance of the positions' centres and (sign-free) unit quaternions from
/// the keys', and of their times.
fn distance(keys: &[(f64, Vector3<f64>, UnitQuaternion<f64>)], got: &[Position]) -> f64 {
    assert_eq!(keys.len(), got.len());
    keys.iter()
        .zip(got)
        .map(|((t, c, q), p)| {
            let r = p.rotation / p.rotation.norm();
            let dq = (r - q.into_inner()).norm().min((r + q.into_inner()).norm());
            let dt = p.time.map_or(0.0, |s| (s - t).abs());
            (p.center - c).norm().max(dq).max(dt)
        })
        .fold(0.0, f64::max)
}

fn tum(keys: &[(f64, Vector3<f64>, UnitQuaternion<f64>)]) -> String {
    let mut s = String::from("# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n");
    for (t, c, q) in keys {
        s += &format!(
            "{t:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}\n",
            c.x, c.y, c.z, q.i, q.j, q.k, q.w
        );
    }
    s
}

/// The keys through `ratmotion fit` (the format recognised from the content), sampled at
/// their times by `ratmotion sample --times`, and the sample read back as a CSV log.
fn fit_sample_read_back(dir: &Path, file: &str, text: &str, extra: &[&str]) -> Vec<Position> {
    fit_sample_read_back_at(dir, file, text, extra, &keys())
}

/// [`fit_sample_read_back`] sampled at the times of `keys`.
fn fit_sample_read_back_at(
    dir: &Path,
    file: &str,
    text: &str,
    extra: &[&str],
    keys: &[(f64, Vector3<f64>, UnitQuaternion<f64>)],
) -> Vec<Position> {
    let input = dir.join(file);
    std::fs::write(&input, text).unwrap();
    let motion = dir.join(format!("{file}.motion.json"));
    let mut args = vec!["fit", p(&input), "-o", p(&motion)];
    args.extend_from_slice(extra);
    let o = ratmotion(&args);
    assert!(o.status.success(), "{file}: {}", stderr(&o));
    let times = dir.join("times.txt");
    let list: String = keys.iter().map(|(t, _, _)| format!("{t:?}\n")).collect();
    std::fs::write(&times, list).unwrap();
    let sampled = dir.join(format!("{file}.csv"));
    let o = ratmotion(&[
        "sample",
        p(&motion),
        "--times",
        p(&times),
        "-o",
        p(&sampled),
    ]);
    assert!(o.status.success(), "{file}: {}", stderr(&o));
    let csv = std::fs::read_to_string(&sampled).unwrap();
    assert_eq!(recognise(&csv).unwrap(), InputFormat::Csv);
    read_log(&csv, &LogOptions::DEFAULT).unwrap().positions
}

#[test]
fn each_format_reads_fits_samples_and_reads_back_to_the_keys() {
    let d = scratch("round-trips");
    let keys = keys();
    // TUM, recognised by its header comment
    let text = tum(&keys);
    let read = read_log(&text, &LogOptions::DEFAULT).unwrap();
    assert_eq!(read.format, InputFormat::Tum);
    assert!(distance(&keys, &read.positions) < 1e-15);
    let back = fit_sample_read_back(&d, "keys.tum", &text, &[]);
    assert!(distance(&keys, &back) < 1e-12, "{}", distance(&keys, &back));
    // CSV, columns in an order of its own and the quaternion scalar last
    let mut csv = String::from("qx,qy,qz,qw,time,x,y,z\n");
    for (t, c, q) in &keys {
        csv += &format!(
            "{:?},{:?},{:?},{:?},{t:?},{:?},{:?},{:?}\n",
            q.i, q.j, q.k, q.w, c.x, c.y, c.z
        );
    }
    let back = fit_sample_read_back(&d, "keys.csv", &csv, &[]);
    assert!(distance(&keys, &back) < 1e-12, "{}", distance(&keys, &back));
    // KITTI: the rotation matrices, times from a file
    let mut kitti = String::new();
    for (_, c, q) in &keys {
        let m = q.to_rotation_matrix().into_inner();
        for i in 0..3 {
            kitti += &format!("{:?} {:?} {:?} {:?}", m[(i, 0)], m[(i, 1)], m[(i, 2)], c[i]);
            kitti += if i < 2 { " " } else { "\n" };
        }
    }
    let kitti_times = d.join("kitti-times.txt");
    let list: String = keys.iter().map(|(t, _, _)| format!("{t:?}\n")).collect();
    std::fs::write(&kitti_times, list).unwrap();
    let back = fit_sample_read_back(&d, "keys.kitti", &kitti, &["--times", p(&kitti_times)]);
    assert!(distance(&keys, &back) < 1e-12, "{}", distance(&keys, &back));
    // the JSON positions file with scalar-last rotations
    let json = format!(
        "{{\"positions\": [{}]}}",
        keys.iter()
            .map(|(t, c, q)| format!(
                "{{\"time\": {t:?}, \"center\": [{:?}, {:?}, {:?}], \"rotation_xyzw\": [{:?}, {:?}, {:?}, {:?}]}}",
                c.x, c.y, c.z, q.i, q.j, q.k, q.w
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let back = fit_sample_read_back(&d, "keys.json", &json, &[]);
    assert!(distance(&keys, &back) < 1e-12, "{}", distance(&keys, &back));
}

#[test]
fn euroc_ground_truth_reads_nanoseconds_as_seconds_and_skips_the_estimates() {
    // the ground truth's own header (state_groundtruth_estimate0/data.csv) names no unit for
    // its nanoseconds; the sensors' files, and some converters, write `[ns]`
    for header in [
        "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n",
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]\n",
    ] {
        euroc_reads(
            header,
            if header.contains("[ns]") {
                "euroc-ns"
            } else {
                "euroc"
            },
        );
    }
}

fn euroc_reads(header: &str, name: &str) {
    let keys = keys();
    let mut text = String::from(header);
    for (t, c, q) in &keys {
        // 19 digits, beyond f64's 16: the reader splits seconds and nanoseconds
        let ns = 1_403_636_579_758_555_392u64 + (t * 1e9).round() as u64;
        text += &format!(
            "{ns},{:?},{:?},{:?},{:?},{:?},{:?},{:?},9,9,9,0,0,0,0,0,0\n",
            c.x, c.y, c.z, q.w, q.i, q.j, q.k
        );
    }
    assert_eq!(recognise(&text).unwrap(), InputFormat::Euroc);
    // a time with a fraction under a header without a unit is some other tool's seconds:
    // refused, not read as 1.4 s of nanoseconds
    if !header.contains("[ns]") {
        let first = text.lines().nth(1).unwrap();
        let ns = first.split(',').next().unwrap();
        let seconds = text.replacen(ns, "1403636579.758555", 1);
        let e = refused(&seconds);
        assert!(
            e.contains("line 2: the time \"1403636579.758555\" is not an integer"),
            "{e}"
        );
        let e = read_times(&seconds).unwrap_err();
        assert!(
            e.contains("line 2: the time \"1403636579.758555\" is not an integer"),
            "{e}"
        );
    }
    let log = read_log(&text, &LogOptions::DEFAULT).unwrap();
    // the log itself as `sample --times`: the times `fit` gave its poses, to the bit, on the
    // data's own lines
    let times = read_times(&text).unwrap();
    assert_eq!(times.len(), log.positions.len());
    for (l, ((line, t), p)) in times.iter().zip(&log.positions).enumerate() {
        assert_eq!((*line, *t), (l + 2, p.time.unwrap()));
    }
    // the estimator's velocity columns (9, 9, 9) are not read
    assert!(log.positions.iter().all(|p| p.linear_velocity.is_none()));
    // 1 403 636 579.758 555 392 s, to f64's 2.4e-7 s at this size
    let base = log.positions[0].time.unwrap();
    assert!((base - 1_403_636_579.758_555).abs() < 1e-6, "{base}");
    for ((t, c, _), p) in keys.iter().zip(&log.positions) {
        let s = p.time.unwrap() - base;
        assert!((s - t).abs() < 5e-7, "{s} against {t}");
        assert_eq!(p.center, *c);
    }
    let shifted: Vec<_> = keys
        .iter()
        .zip(&log.positions)
        .map(|(&(_, c, q), p)| (p.time.unwrap(), c, q))
        .collect();
    assert!(distance(&shifted, &log.positions) < 1e-15);
    // fitted, sampled at its own times and read back: the poses it was given
    let d = scratch(name);
    let back = fit_sample_read_back_at(&d, "data.csv", &text, &[], &shifted);
    assert!(
        distance(&shifted, &back) < 1e-9,
        "{}",
        distance(&shifted, &back)
    );
}

#[test]
fn ros_exports_read_the_pose_fields_and_the_measurement_stamp() {
    // `rostopic echo -p` of a PoseStamped and of an Odometry: the stamps in nanoseconds, the
    // receipt time %time (here 3 ms late) not read where header.stamp is, the twist (in the
    // child frame) and the covariances not read
    let keys = keys();
    let base = 1_403_636_579_758_555_392u64;
    let stamp = |t: f64| base + (t * 1e9).round() as u64;
    let pose_header = "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.pose.position.x,field.pose.position.y,field.pose.position.z,field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,field.pose.orientation.w\n";
    let odom_header = "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.child_frame_id,field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.position.z,field.pose.pose.orientation.x,field.pose.pose.orientation.y,field.pose.pose.orientation.z,field.pose.pose.orientation.w,field.pose.covariance0,field.pose.covariance35,field.twist.twist.linear.x,field.twist.twist.angular.z\n";
    let mut pose = String::from(pose_header);
    let mut odom = String::from(odom_header);
    for (l, (t, c, q)) in keys.iter().enumerate() {
        let (late, s) = (stamp(t + 0.003), stamp(*t));
        pose += &format!(
            "{late},{l},{s},world,{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
            c.x, c.y, c.z, q.i, q.j, q.k, q.w
        );
        odom += &format!(
            "{late},{l},{s},odom,base_link,{:?},{:?},{:?},{:?},{:?},{:?},{:?},0.01,0.01,9,9\n",
            c.x, c.y, c.z, q.i, q.j, q.k, q.w
        );
    }
    let t0 = (base / 1_000_000_000) as f64 + (base % 1_000_000_000) as f64 * 1e-9;
    let shifted: Vec<_> = keys.iter().map(|&(t, c, q)| (t0 + t, c, q)).collect();
    for text in [&pose, &odom] {
        assert_eq!(recognise(text).unwrap(), InputFormat::Csv);
        let log = read_log(text, &LogOptions::DEFAULT).unwrap();
        assert!(
            distance(&shifted, &log.positions) < 5e-7,
            "{}",
            distance(&shifted, &log.positions)
        );
        assert!(
            log.positions
                .iter()
                .all(|p| p.linear_velocity.is_none() && p.velocity.is_none())
        );
        // its own --times: the stamps `fit` read, to the bit
        let times = read_times(text).unwrap();
        for ((line, t), p) in times.iter().zip(&log.positions) {
            assert_eq!(*t, p.time.unwrap(), "line {line}");
        }
    }
    // a field the reader does not know is refused by its name, not read over
    let unknown = pose.replace("field.header.stamp", "field.header.stamped_by");
    let e = refused(&unknown);
    assert!(
        e.contains("column \"field.header.stamped_by\" is not known"),
        "{e}"
    );
    // without header.stamp the receipt time is the time
    let no_stamp: String = pose
        .lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(2);
            f.join(",") + "\n"
        })
        .collect();
    let log = read_log(&no_stamp, &LogOptions::DEFAULT).unwrap();
    let late = log.positions[0].time.unwrap() - t0;
    assert!((late - 0.003).abs() < 1e-6, "{late}");
    // a stamp with a fraction is some other tool's seconds: refused, saying how to name them
    let seconds = pose.replacen(&format!(",{},", stamp(0.0)), ",1403636579.758555,", 1);
    let e = refused(&seconds);
    assert!(
        e.contains("line 2: the time \"1403636579.758555\" is not an integer: EuRoC's and ROS's exports write their times as nanoseconds; for seconds, name the unit in the header (`#timestamp [s]`, `field.header.stamp [s]`)"),
        "{e}"
    );
    let named = seconds
        .replace("field.header.stamp", "field.header.stamp [s]")
        .lines()
        .take(2)
        .collect::<Vec<_>>()
        .join("\n");
    let log = read_log(&(named + "\n"), &LogOptions::DEFAULT).unwrap();
    assert_eq!(log.positions[0].time, Some(1_403_636_579.758_555));
}

#[test]
fn a_times_file_reads_its_times_as_fit_reads_a_logs() {
    // the time column by name and unit, a header of one name, plain lines, and what is refused
    for (text, expected) in [
        (
            "x,y,z,time [ms],qw,qx,qy,qz\n0,0,0,1500,1,0,0,0\n0,0,0,2250,1,0,0,0\n",
            vec![(2, 1.5), (3, 2.25)],
        ),
        ("time [us]\n1\n2500000\n", vec![(2, 1e-6), (3, 2.5)]),
        (
            "# timestamp tx ty tz qx qy qz qw\n0.5 0 0 0 0 0 0 1\n\n0.75 0 0 0 0 0 0 1\n",
            vec![(2, 0.5), (4, 0.75)],
        ),
        ("0.5\n1\n", vec![(1, 0.5), (2, 1.0)]),
    ] {
        assert_eq!(read_times(text).unwrap(), expected, "{text:?}");
    }
    for (text, message) in [
        ("0\ninf\n", "line 2: the time is inf: give a finite number"),
        ("0\nNaN\n", "line 2: the time is NaN: give a finite number"),
        ("time [days]\n1\n", "time unit [days] not known"),
    ] {
        let e = read_times(text).unwrap_err();
        assert!(e.contains(message), "{e}");
    }
}

#[test]
fn comma_separated_numbers_without_a_header_are_refused_asking_for_one() {
    // a TUM log written with commas (its header comment kept), and a CSV that lost its names
    for (text, line, count) in [
        (
            "# timestamp tx ty tz qx qy qz qw\n1305031102.1758,1.3405,0.6266,1.6575,0.6574,0.6126,-0.2949,-0.3248\n",
            2,
            8,
        ),
        ("0,0,0,0,0,0,0,1,0,0,0,1\n1,1,0,0,0,0,0,1,0,0,0,1\n", 1, 12),
    ] {
        let e = recognise(text).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "cannot tell the file's format: line {line} holds {count} comma-separated numbers, but no header line names the columns: add one, such as `time,x,y,z,qx,qy,qz,qw` (the quaternion's order is read from the names; TUM and KITTI files separate their numbers by spaces); give --input-format json, csv, tum, kitti or euroc"
            )
        );
    }
}

#[test]
fn eight_numbers_without_a_header_are_refused_not_read_in_one_order() {
    // the same numbers are two different rotations in the two orders
    let keys = keys();
    let text: String = tum(&keys)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = recognise(&text).unwrap_err();
    assert_eq!(e, LogError::AmbiguousOrder { line: 1 });
    let message = e.to_string();
    assert!(message.contains("--input-format tum"), "{message}");
    assert!(message.contains("time,x,y,z,qw,qx,qy,qz"), "{message}");
    // named, each order reads as what it is
    let tum = read_log(&text, &LogOptions::DEFAULT.with_format(InputFormat::Tum)).unwrap();
    assert!(distance(&keys, &tum.positions) < 1e-15);
    let swapped = format!("time,x,y,z,qw,qx,qy,qz\n{}", text.replace(' ', ","));
    let wrong = read_log(&swapped, &LogOptions::DEFAULT).unwrap();
    assert!(distance(&keys, &wrong.positions) > 0.1);
    // and the command says it too, changing nothing
    let d = scratch("ambiguous");
    let input = d.join("log.txt");
    std::fs::write(&input, &text).unwrap();
    let motion = d.join("m.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("log.txt: line 1: eight numbers"),
        "{}",
        stderr(&o)
    );
    assert!(!motion.exists());
    let o = ratmotion(&["fit", p(&input), "--input-format", "tum", "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn repeated_times_name_both_lines_or_are_dropped_on_request() {
    let keys = keys();
    let mut text = tum(&keys);
    // line 5 (the third pose) written twice, the repeat a little off
    let third: Vec<&str> = text.lines().collect();
    let repeat = third[4].replacen(' ', " 9", 2);
    text = text.replacen(third[4], &format!("{}\n{repeat}", third[4]), 1);
    let e = read_log(&text, &LogOptions::DEFAULT).unwrap_err();
    assert_eq!(
        e,
        LogError::RepeatedTime {
            first: 5,
            second: 6,
            time: 1.0
        }
    );
    assert!(e.to_string().contains("--drop-repeated-times"));
    let log = read_log(&text, &LogOptions::DEFAULT.with_drop_repeated_times(true)).unwrap();
    assert_eq!(log.dropped_repeats, 1);
    assert!(distance(&keys, &log.positions) < 1e-15);
    // a time going back
    let back = text.replacen("\n1.3 ", "\n0.9 ", 1);
    let e = read_log(&back, &LogOptions::DEFAULT.with_drop_repeated_times(true)).unwrap_err();
    assert!(
        matches!(
            e,
            LogError::TimeBackwards {
                first: 5,
                second: 7,
                ..
            }
        ),
        "{e}"
    );
    // the command: the note counts the dropped poses
    let d = scratch("repeats");
    let input = d.join("log.tum");
    std::fs::write(&input, &text).unwrap();
    let o = ratmotion(&["fit", p(&input), "-o", p(&d.join("m.json"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("lines 5 and 6 both have time 1"),
        "{}",
        stderr(&o)
    );
    let o = ratmotion(&[
        "fit",
        p(&input),
        "--drop-repeated-times",
        "-o",
        p(&d.join("m.json")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("dropped 1 pose whose time repeated"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn matrices_and_euler_angles_read_as_scipy_reads_them() {
    // SciPy 1.17: Rotation.from_euler('xyz', [10, 20, 30], degrees=True).as_quat() (x, y, z, w)
    // and from_euler('zxz', [0.3, -1.2, 2.5])
    let reference = [
        (
            "xyz",
            [10.0, 20.0, 30.0],
            true,
            [
                0.9515485246437885,
                0.03813457647485015,
                0.18930785741199999,
                0.2392983377447303,
            ],
        ),
        (
            "ZYX",
            [30.0, 20.0, 10.0],
            true,
            [
                0.9515485246437885,
                0.03813457647485015,
                0.18930785741199999,
                0.2392983377447303,
            ],
        ),
        (
            "XYZ",
            [10.0, 20.0, 30.0],
            true,
            [
                0.943714364147489,
                0.12767944069578063,
                0.14487812541736914,
                0.2685358227515692,
            ],
        ),
        (
            "zxz",
            [0.3, -1.2, 2.5],
            false,
            [
                0.14027993640001152,
                -0.25611963592413284,
                -0.5032135280929486,
                0.8133267588626022,
            ],
        ),
    ];
    for (seq, angles, degrees, [w, x, y, z]) in reference {
        let text = format!(
            "time,x,y,z,e1,e2,e3\n0,0,0,0,{},{},{}\n1,1,0,0,0,0,0\n",
            angles[0], angles[1], angles[2]
        );
        let options = LogOptions::DEFAULT.with_euler(EulerSequence::parse(seq).unwrap(), degrees);
        let q = read_log(&text, &options).unwrap().positions[0].rotation;
        let scipy = Quaternion::new(w, x, y, z);
        assert!(
            (q - scipy).norm().min((q + scipy).norm()) < 1e-15,
            "{seq}: {q:?}"
        );
        // without --euler the angles are refused, saying how to choose
        let e = read_log(&text, &LogOptions::DEFAULT).unwrap_err();
        assert!(e.to_string().contains("--euler"), "{e}");
    }
    for bad in ["xy", "xxy", "xYz", "abc"] {
        assert!(EulerSequence::parse(bad).is_err(), "{bad}");
    }
    // a matrix, row by row; a reflection is refused naming its line
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -2.0, 1.1));
    let m = q.to_rotation_matrix().into_inner();
    let mut text = String::from("t,x,y,z,r00,r01,r02,r10,r11,r12,r20,r21,r22\n0,1,2,3");
    for i in 0..3 {
        for j in 0..3 {
            text += &format!(",{:?}", m[(i, j)]);
        }
    }
    text += "\n1,1,2,4,1,0,0,0,1,0,0,0,-1\n";
    let e = read_log(&text, &LogOptions::DEFAULT).unwrap_err();
    assert!(matches!(e, LogError::Line { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("not a rotation"), "{e}");
    let fixed = text.replace(",0,0,-1\n", ",0,0,1\n");
    let r = read_log(&fixed, &LogOptions::DEFAULT).unwrap().positions[0].rotation;
    assert!((r - q.into_inner()).norm().min((r + q.into_inner()).norm()) < 1e-14);
}

#[test]
fn a_csv_written_by_pandas_reads_with_its_index_column() {
    // DataFrame.to_csv() writes an unnamed index column first; read back and written again
    // it is `Unnamed: 0`
    for index in ["", "Unnamed: 0"] {
        let mut text = format!("{index},time,x,y,z,qw,qx,qy,qz\n");
        for (k, (t, c, q)) in keys().iter().enumerate() {
            text += &format!(
                "{k},{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
                c.x, c.y, c.z, q.w, q.i, q.j, q.k
            );
        }
        assert_eq!(recognise(&text).unwrap(), InputFormat::Csv, "{index:?}");
        let log = read_log(&text, &LogOptions::DEFAULT).unwrap();
        assert!(distance(&keys(), &log.positions) < 1e-15, "{index:?}");
    }
    // an unnamed column between named ones is refused, naming it and its neighbours
    let text = "time,,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,1,0,0,0\n";
    assert_eq!(recognise(text).unwrap(), InputFormat::Csv);
    let e = refused(text);
    assert!(
        e.contains("column 2 has no name (between \"time\" and \"x\")"),
        "{e}"
    );
}

#[test]
fn a_csv_with_trailing_commas_reads_as_without() {
    // spreadsheets and hand-written loggers end every line with a comma
    let mut text = "time,x,y,z,qw,qx,qy,qz,\n".to_string();
    for (t, c, q) in keys() {
        text += &format!(
            "{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},\n",
            c.x, c.y, c.z, q.w, q.i, q.j, q.k
        );
    }
    assert_eq!(recognise(&text).unwrap(), InputFormat::Csv);
    let log = read_log(&text, &LogOptions::DEFAULT).unwrap();
    assert!(distance(&keys(), &log.positions) < 1e-15);
    // a row without its trailing comma has one field fewer than the header: named
    // (the row of t = 0.4, line 3, is followed by t = 1.0's)
    let short = text.replacen(",\n1.0,", "\n1.0,", 1);
    let e = refused(&short);
    assert!(
        e.contains("line 3: 8 fields where the header names 9"),
        "{e}"
    );
}

#[test]
fn csv_headers_that_do_not_say_one_pose_are_refused_naming_the_column() {
    let cases = [
        (
            "time,x,y,z,qw,qx,qy,qz,px\n0,0,0,0,1,0,0,0,1\n",
            "column \"px\" is not known",
        ),
        (
            "time,x,y,qw,qx,qy,qz\n0,0,0,1,0,0,0\n",
            "the centre lacks column z",
        ),
        // angles by their aircraft names: not read as a convention, the way to say it named
        (
            "time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n",
            "column \"roll\" is not known; the columns read are time, x,y,z (or cx,cy,cz, tx,ty,tz), qw,qx,qy,qz, r00…r22, e1,e2,e3, wx,wy,wz, vx,vy,vz, dx,dy,dz, u, s; Euler angles are read from columns e1,e2,e3 in the order of --euler SEQ: roll, pitch, yaw about the fixed x, y, z axes (ROS's and aerospace's convention, yaw applied last) are e1,e2,e3 with --euler xyz, and --degrees if they are in degrees",
        ),
        (
            "time,x,y,z,qw,qx,qy\n0,0,0,0,1,0,0\n",
            "the quaternion lacks column qz",
        ),
        ("time,x,y,z\n0,0,0,0\n", "no rotation columns"),
        (
            "time,x,y,z,qw,qx,qy,qz,e1,e2,e3\n0,0,0,0,1,0,0,0,0,0,0\n",
            "several rotations",
        ),
        (
            "time,x,y,z,qw,qx,qy,qz,x\n0,0,0,0,1,0,0,0,0\n",
            "named twice",
        ),
        (
            "time,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,zero,1,0,0,0\n",
            "line 3: z: \"zero\" is not a number",
        ),
        (
            "time,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,1,0,0\n",
            "line 3: 6 fields where the header names 8",
        ),
        (
            "time [fortnights],x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n",
            "time unit [fortnights] not known",
        ),
        ("1 2 3 4 5\n", "line 1 has 5 numbers"),
        ("hello world\n", "neither numbers nor a CSV header"),
        // JSON positions as a bare array: recognised as JSON, and told how to wrap them
        (
            "[{\"center\": [0, 0, 0], \"rotation\": [1, 0, 0, 0]}]\n",
            "the positions are a bare JSON array; the input is an object, {\"positions\": [ … ]}: wrap the array in one at line 1, column 1",
        ),
        ("", "no data line"),
    ];
    for (text, expected) in cases {
        let e = refused(text);
        assert!(e.contains(expected), "{text:?}: {e}");
    }
    // a KITTI log with its own times refused, and the wrong number of times
    let kitti = "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n";
    let e = read_log(kitti, &LogOptions::DEFAULT.with_times(vec![0.0])).unwrap_err();
    assert!(e.to_string().contains("1 times for 2 poses"), "{e}");
    let log = read_log(kitti, &LogOptions::DEFAULT.with_time_step(0.1)).unwrap();
    assert_eq!(log.positions[1].time, Some(0.1));
    // a step that is not positive, its number as the message helpers print it
    for (dt, shown) in [
        (0.0, "--dt 0:"),
        (-0.5, "--dt -0.5:"),
        (-1e-300, "--dt -1e-300:"),
    ] {
        let e = read_log(kitti, &LogOptions::DEFAULT.with_time_step(dt)).unwrap_err();
        assert!(
            e.to_string().contains(&format!(
                "{shown} give a positive, finite step between the poses"
            )),
            "{e}"
        );
    }
    let e = read_log(&tum(&keys()), &LogOptions::DEFAULT.with_time_step(0.1)).unwrap_err();
    assert!(e.to_string().contains("has its own"), "{e}");
}

#[test]
fn the_tum_benchmark_log_reads_as_it_is_written() {
    // freiburg1_xyz's ground truth, as the TUM benchmark distributes it (three comment lines)
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tum-fr1-xyz-groundtruth.txt");
    let text = std::fs::read_to_string(path).unwrap();
    assert_eq!(recognise(&text).unwrap(), InputFormat::Tum);
    let log = read_log(&text, &LogOptions::DEFAULT).unwrap();
    assert_eq!(log.positions.len(), 3000);
    assert_eq!(log.dropped_repeats, 0);
    // the first data line: 1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986
    let first = &log.positions[0];
    assert_eq!(first.time, Some(1_305_031_098.665_9));
    assert_eq!(first.center, Vector3::new(1.3563, 0.6305, 1.6380));
    assert_eq!(
        first.rotation,
        Quaternion::new(-0.3986, 0.6132, 0.5962, -0.3311)
    );
    let times: Vec<f64> = log.positions.iter().map(|p| p.time.unwrap()).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]));
}

/// The keys written as TUM into `dir` and fitted by `ratmotion fit`: the motion file.
fn fitted_keys(dir: &Path) -> std::path::PathBuf {
    let input = dir.join("keys.tum");
    std::fs::write(&input, tum(&keys())).unwrap();
    let motion = dir.join("m.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
    motion
}

/// `ratmotion sample MOTION ARGS` as CSV and as `--format npy`: the CSV's numbers row by
/// row, and the `.npy`'s header dictionary and numbers, after checking its framing (NumPy's
/// format 1.0: magic, version, the header's length, the header padded to 64 bytes and
/// ending in a newline).
fn csv_and_npy(motion: &Path, args: &[&str]) -> (Vec<f64>, String, Vec<f64>) {
    let run = |extra: &[&str]| {
        let mut all = vec!["sample", p(motion)];
        all.extend_from_slice(args);
        all.extend_from_slice(extra);
        let o = ratmotion(&all);
        assert!(o.status.success(), "{all:?}: {}", stderr(&o));
        o.stdout
    };
    let rows: Vec<f64> = String::from_utf8(run(&[]))
        .unwrap()
        .lines()
        .skip(1)
        .flat_map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect();
    let bytes = run(&["--format", "npy"]);
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let length = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + length) % 64, 0);
    let header = std::str::from_utf8(&bytes[10..10 + length])
        .unwrap()
        .to_string();
    assert!(header.ends_with('\n'));
    let data: Vec<f64> = bytes[10 + length..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    (rows, header, data)
}

#[test]
fn sample_writes_npy_and_tum_and_refuses_what_they_cannot_hold() {
    let d = scratch("npy");
    let motion = fitted_keys(&d);
    // by time with velocities (the general path)
    let (rows, header, data) = csv_and_npy(&motion, &["--dt", "0.25", "--velocities"]);
    assert!(
        header.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (13, 15), }"),
        "{header}"
    );
    assert_eq!(rows.len(), 13 * 15);
    assert_eq!(data, rows);
    // the fast path (--per-segment, no velocities), with a point: the CSV's numbers bit
    // for bit
    let (rows, header, data) = csv_and_npy(&motion, &["--per-segment", "7", "--point", "1,-2,0.5"]);
    assert!(header.contains("'shape': (43, 11)"), "{header}");
    assert_eq!(data, rows);
    // TUM lines: the pose at each time, scalar last, read back as TUM
    let times = d.join("times.txt");
    let list: String = keys().iter().map(|(t, _, _)| format!("{t:?}\n")).collect();
    std::fs::write(&times, list).unwrap();
    let out = ratmotion(&[
        "sample",
        p(&motion),
        "--times",
        p(&times),
        "--format",
        "tum",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let back = read_log(
        &String::from_utf8(out.stdout).unwrap(),
        &LogOptions::DEFAULT,
    )
    .unwrap();
    assert_eq!(back.format, InputFormat::Tum);
    assert!(distance(&keys(), &back.positions) < 1e-12);
    for (args, message) in [
        (
            vec!["--per-segment", "4"],
            "--format tum writes a time a line",
        ),
        (
            vec!["--dt", "0.1", "--point", "1,0,0"],
            "holds the pose only",
        ),
        (vec!["--dt", "0.1", "--velocities"], "holds the pose only"),
    ] {
        let mut all = vec!["sample", p(&motion), "--format", "tum"];
        all.extend(args);
        let o = ratmotion(&all);
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains(message), "{}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn a_file_of_the_wrong_kind_is_named_with_the_command_that_takes_it() {
    let d = scratch("kinds");
    let log = d.join("keys.tum");
    std::fs::write(&log, tum(&keys())).unwrap();
    let bare = d.join("bare.txt");
    let text: String = tum(&keys())
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&bare, text).unwrap();
    let motion = d.join("m.json");
    assert!(
        ratmotion(&["fit", p(&log), "-o", p(&motion)])
            .status
            .success()
    );
    let export = d.join("paths.json");
    assert!(
        ratmotion(&["export", p(&motion), "--point", "0,0,0", "-o", p(&export)])
            .status
            .success()
    );
    let (x, v) = (d.join("x.json"), d.join("v.html"));
    let cases: Vec<(Vec<&str>, String)> = vec![
        (vec!["fit", p(&motion), "-o", p(&x)], "this is a motion file (`ratmotion fit` wrote it), not positions: sample, check".into()),
        (vec!["fit", p(&export), "-o", p(&x)], "this is an export of body-point paths (`ratmotion export` wrote it), not positions".into()),
        (vec!["sample", p(&export), "--per-segment", "2"], "this is an export of body-point paths (`ratmotion export` wrote it), not a motion file".into()),
        (vec!["check", p(&log)], format!("this is a TUM log of positions, not a motion file: fit it first (`ratmotion fit {} -o MOTION.json`)", p(&log))),
        (vec!["view", p(&bare), "-o", p(&v)], "--input-format tum".into()),
    ];
    for (args, message) in cases {
        let o = ratmotion(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(&message), "{args:?}: {}", stderr(&o));
    }
    assert!(!x.exists() && !v.exists());
}

#[test]
fn exports_of_a_timed_motion_keep_its_times_and_cad_headers_their_own_name_and_date() {
    let d = scratch("timed-export");
    let motion = fitted_keys(&d);
    // NURBS: each junction knot at its key's time, the orientations and the map's points
    let nurbs = d.join("paths.nurbs.json");
    let o = ratmotion(&[
        "export",
        p(&motion),
        "--point",
        "0,0,0",
        "--format",
        "nurbs",
        "-o",
        p(&nurbs),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&nurbs).unwrap()).unwrap();
    let times: Vec<f64> = keys().iter().map(|(t, _, _)| *t).collect();
    for k in v["paths"][0]["knot_continuity"].as_array().unwrap() {
        if k["junction"].as_bool().unwrap() {
            let u = k["u"].as_f64().unwrap();
            assert_eq!(k["time"].as_f64().unwrap(), times[u as usize], "{k}");
        }
    }
    for o in v["motion"]["orientations"].as_array().unwrap() {
        let i = o["position"].as_u64().unwrap() as usize;
        assert_eq!(o["time"].as_f64().unwrap(), times[i]);
    }
    let map_times: Vec<f64> = v["motion"]["time_map"]["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(map_times, times);
    // Bézier pieces: the times at their ends, consistent with sampling the motion there
    let json = d.join("paths.json");
    assert!(
        ratmotion(&["export", p(&motion), "--point", "0,0,0", "-o", p(&json)])
            .status
            .success()
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&motion).unwrap())
        .unwrap();
    for piece in v["paths"][0]["pieces"].as_array().unwrap() {
        for end in 0..2 {
            let (u, t) = (
                piece["u"][end].as_f64().unwrap(),
                piece["time"][end].as_f64().unwrap(),
            );
            assert!(
                (m.parameter_at_time(t).unwrap().0 - u).abs() < 1e-12,
                "{piece}"
            );
        }
    }
    // STEP and IGES: no time, said in the summary; the header names the file and its date
    let step = d.join("gripper paths.step");
    let o = Command::new(env!("CARGO_BIN_EXE_ratmotion"))
        .args([
            "export",
            p(&motion),
            "--point",
            "0,0,0",
            "--format",
            "step",
            "-o",
            p(&step),
        ])
        .env("SOURCE_DATE_EPOCH", "1766000000")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("note: STEP has no time"),
        "{}",
        stderr(&o)
    );
    let text = std::fs::read_to_string(&step).unwrap();
    assert!(
        text.contains("FILE_NAME('gripper paths.step','2025-12-17T19:33:20',"),
        "{}",
        &text[..400]
    );
    let iges = d.join("part.igs");
    let o = Command::new(env!("CARGO_BIN_EXE_ratmotion"))
        .args([
            "export",
            p(&motion),
            "--point",
            "0,0,0",
            "--format",
            "iges",
            "-o",
            p(&iges),
        ])
        .env("SOURCE_DATE_EPOCH", "1766000000")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(stderr(&o).contains("note: IGES has no time"));
    let global: String = std::fs::read_to_string(&iges)
        .unwrap()
        .lines()
        .filter(|l| l.get(72..73) == Some("G"))
        .map(|l| &l[..72])
        .collect();
    assert!(global.contains(",8Hpart.igs,"), "{global}");
    assert_eq!(global.matches("15H20251217.193320").count(), 2, "{global}");
}

#[test]
fn check_reports_no_false_kinks_far_from_the_origin() {
    // the keys moved 1e8 and 1e9 away: their coordinates keep 7–8 digits of the motion, and
    // the junction angles check resolves shrink with them, so rounding is not a kink
    let d = scratch("offsets");
    for offset in [1e8, 1e9] {
        let moved: Vec<_> = keys()
            .into_iter()
            .map(|(t, c, q)| (t, c + Vector3::new(offset, -0.5 * offset, 0.25 * offset), q))
            .collect();
        let input = d.join(format!("far-{offset:e}.tum"));
        std::fs::write(&input, tum(&moved)).unwrap();
        let motion = d.join(format!("far-{offset:e}.motion.json"));
        let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
        let b = format!(
            "{},{},{},{},{},{}",
            offset - 1.0,
            -0.5 * offset - 1.0,
            0.25 * offset - 1.0,
            offset + 1.0,
            -0.5 * offset + 1.0,
            0.25 * offset + 1.0
        );
        let o = ratmotion(&["check", p(&motion), "--box", &b]);
        assert!(
            o.status.success(),
            "offset {offset:e}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
}

#[test]
fn approximate_carries_the_benchmark_log_by_few_keys_within_the_tolerance() {
    let dir = scratch("approximate");
    let log =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tum-fr1-xyz-groundtruth.txt");
    let (motion, report) = (dir.join("m.json"), dir.join("report.json"));
    let o = ratmotion(&[
        "approximate",
        p(&log),
        "--tolerance",
        "2mm,1deg",
        "--report",
        p(&report),
        "-o",
        p(&motion),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stderr(&o);
    assert!(
        summary.starts_with("approximated 3000 samples by ")
            && summary.contains("within 0.002 m and 1°"),
        "{summary}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let keys = r["keys"].as_array().unwrap().len();
    // the library's test asserts the count (197 on 2026-12-17); here the report agrees
    // with the summary and the tolerance was met
    assert!(summary.contains(&format!("by {keys} keys")), "{summary}");
    assert!((150..=250).contains(&keys), "{keys}");
    assert!(r["max_position_error"].as_f64().unwrap() <= 0.002);
    assert!(r["max_angle_error_degrees"].as_f64().unwrap() <= 1.0);
    // the motion passes `check`, timed like the log
    let c = ratmotion(&["check", p(&motion)]);
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stdout));
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&motion).unwrap())
        .unwrap();
    assert_eq!(m.segment_count(), keys - 1);
    let (a, b) = m.time_range().unwrap();
    assert_eq!((a, b), (1_305_031_098.665_9, 1_305_031_128.755_5));
    // a tolerance without its units is refused, saying how to write one
    let o = ratmotion(&[
        "approximate",
        p(&log),
        "--tolerance",
        "1,0.5",
        "-o",
        p(&motion),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("e.g. 1mm,0.5deg"), "{}", stderr(&o));
}

#[test]
fn a_log_with_a_tracking_gap_says_which_intervals_are_in_pieces_and_samples_by_time() {
    // the tumbling body every 0.1 s with nothing from 2.0 s to 4.0 s: the gap's interval
    // is carried by several segments (maths (K8)), which the summary says; sampled at the
    // key times, the keys come back
    let body = rational_motion_testkit::TumblingBody::new(6.0);
    let keys: Vec<(f64, Vector3<f64>, UnitQuaternion<f64>)> = (0..=60)
        .map(|i| f64::from(i) * 0.1)
        .filter(|t| !(*t > 2.05 && *t < 3.95))
        .map(|t| {
            (
                t,
                body.center(t).0,
                UnitQuaternion::from_quaternion(body.rotation(t).0),
            )
        })
        .collect();
    let d = scratch("gap-log");
    let input = d.join("gap.tum");
    std::fs::write(&input, tum(&keys)).unwrap();
    let motion = d.join("gap.motion.json");
    let o = ratmotion(&["fit", p(&input), "--input-format", "tum", "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stderr(&o) + &String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains(&format!("through {} positions (key layout, on the key times; 1 long interval in pieces, where the centre would stray from its spline)", keys.len())),
        "{out}"
    );
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&motion).unwrap())
        .unwrap();
    assert!(m.segment_count() > keys.len() - 1);
    let o = ratmotion(&["check", p(&motion)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    // by time nothing changes: every key comes back at its time
    let back = fit_sample_read_back_at(&d, "gap.tum", &tum(&keys), &[], &keys);
    assert!(distance(&keys, &back) < 1e-12, "{}", distance(&keys, &back));
}
