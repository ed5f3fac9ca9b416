//! The verdict and exit-code logic, on the cases run through OpenImageIO's idiff 2.4.7
//! (docs/diff.md lists them). Pairs: 10x10 grey 0.5; `b` raises one pixel's red by 0.25;
//! `c` also raises another pixel's blue by 0.1.

use limn::diff::{judge, Thresholds, Verdict};
use limn::image::RgbImage;

fn pairs() -> (RgbImage, RgbImage, RgbImage) {
    let a = RgbImage::from_pixels(10, 10, vec![[0.5; 3]; 100]).unwrap();
    let mut b = a.clone();
    b.pixels[3] = [0.75, 0.5, 0.5];
    let mut c = b.clone();
    c.pixels[4] = [0.5, 0.5, 0.6];
    (a, b, c)
}

fn t(fail: f64, failpercent: f64, warn: f64, warnpercent: f64) -> Thresholds {
    Thresholds {
        fail,
        failpercent,
        warn,
        warnpercent,
        hardfail: f64::INFINITY,
    }
}

#[test]
fn cases_where_limn_and_idiff_agree() {
    let (a, b, c) = pairs();
    let d = Thresholds::default();
    // (reference, test, thresholds, idiff's exit code)
    let cases = [
        (&a, &a, d, 0),
        (&a, &b, d, 2),
        // Strictly greater: a 0.25 difference does not exceed 0.25.
        (&a, &b, t(0.25, 0.0, 0.25, 0.0), 0),
        (&a, &b, t(0.3, 0.0, 0.3, 0.0), 0),
        (&a, &b, t(0.2, 0.0, 0.3, 0.0), 2),
        // 1 failing pixel of 100 is not more than 1 %, but is more than 0.99 %.
        (&a, &b, t(0.1, 1.0, 1e-6, 0.0), 1),
        (&a, &b, t(0.1, 0.99, 1e-6, 0.0), 2),
        (&a, &b, t(0.1, 1.0, 1e-6, 1.0), 0),
        (&a, &c, t(0.05, 1.0, 1e-6, 0.0), 2),
        (&a, &c, t(0.2, 1.0, 1e-6, 0.0), 1),
        (&a, &c, t(0.5, 0.0, 0.1, 2.0), 0),
        (&a, &b, t(0.2, 0.0, 0.1, 5.0), 2),
    ];
    for (i, (r, s, th, code)) in cases.iter().enumerate() {
        let (v, _) = judge(r, s, th);
        assert_eq!(v.exit_code(), *code, "case {i}: {th:?}");
    }
}

#[test]
fn warnings_without_failing_pixels() {
    // idiff 2.4.7 passes these (its `nfail <= allowfailures` shortcut returns PASS when no
    // pixel fails, so warnings need a failing pixel). limn warns, as the options describe.
    let (a, b, c) = pairs();
    let (v, counts) = judge(&a, &b, &t(0.3, 0.0, 0.1, 0.0));
    assert_eq!(
        (v, counts.warn_pixels, counts.fail_pixels),
        (Verdict::Warning, 1, 0)
    );
    assert_eq!(judge(&a, &c, &t(0.5, 0.0, 0.1, 1.0)).0, Verdict::Warning);
    assert_eq!(judge(&a, &b, &t(0.3, 0.0, 0.1, 1.0)).0, Verdict::Pass);
}

#[test]
fn hardfail_size_and_codes() {
    let (a, b, _) = pairs();
    let mut th = t(1.0, 0.0, 1.0, 0.0);
    assert_eq!(judge(&a, &b, &th).0, Verdict::Pass);
    th.hardfail = 0.2;
    assert_eq!(judge(&a, &b, &th).0, Verdict::Failure);
    let small = RgbImage::from_pixels(5, 10, vec![[0.5; 3]; 50]).unwrap();
    assert_eq!(
        judge(&a, &small, &Thresholds::default()).0,
        Verdict::SizeMismatch
    );
    let codes: Vec<i32> = [
        Verdict::Pass,
        Verdict::Warning,
        Verdict::Failure,
        Verdict::SizeMismatch,
        Verdict::Unreadable,
    ]
    .iter()
    .map(|v| v.exit_code())
    .collect();
    assert_eq!(codes, [0, 1, 2, 3, 4]);
    assert_eq!(Verdict::Warning.worst(Verdict::Failure), Verdict::Failure);
    assert_eq!(Verdict::Failure.worst(Verdict::Pass), Verdict::Failure);
}
