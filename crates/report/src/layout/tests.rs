//! Range fitting, line breaking, thinning and tick text, each against a hand computation.

use super::*;

#[test]
fn linear_fit_adds_the_margin_on_both_sides() {
    // span 2, 5 % margin = 0.1 on each side
    let r = fit([1.0, 3.0, 2.0].into_iter(), &[], Scale::Linear, 0.05).unwrap();
    assert!(
        (r.0 - 0.9).abs() < 1e-12 && (r.1 - 3.1).abs() < 1e-12,
        "{r:?}"
    );
}

#[test]
fn linear_fit_includes_requested_values() {
    // data in [70, 80], limits +-400: the span is 800, margin 40
    let r = fit(
        [70.0, 80.0].into_iter(),
        &[-400.0, 400.0],
        Scale::Linear,
        0.05,
    )
    .unwrap();
    assert!(
        (r.0 + 440.0).abs() < 1e-9 && (r.1 - 440.0).abs() < 1e-9,
        "{r:?}"
    );
}

#[test]
fn flat_series_gets_five_percent_of_its_value() {
    let r = fit([5.0, 5.0].into_iter(), &[], Scale::Linear, 0.05).unwrap();
    assert_eq!(r, (4.75, 5.25));
    let z = fit([0.0].into_iter(), &[], Scale::Linear, 0.05).unwrap();
    assert_eq!(z, (-1.0, 1.0));
}

#[test]
fn log_fit_rounds_out_to_whole_decades() {
    let r = fit([2e-4, 0.3].into_iter(), &[], Scale::Log, 0.0).unwrap();
    assert!(
        (r.0 - 1e-4).abs() < 1e-18 && (r.1 - 1.0).abs() < 1e-12,
        "{r:?}"
    );
    // a single exact decade still gets one decade of room
    let s = fit([1e-3].into_iter(), &[], Scale::Log, 0.0).unwrap();
    assert!(
        (s.0 - 1e-3).abs() < 1e-15 && (s.1 - 1e-2).abs() < 1e-15,
        "{s:?}"
    );
}

#[test]
fn fit_of_nothing_finite_is_none() {
    assert_eq!(
        fit(
            [f64::NAN, f64::INFINITY].into_iter(),
            &[],
            Scale::Linear,
            0.05
        ),
        None
    );
}

#[test]
fn log_axis_lifts_zeros_and_negatives_to_the_floor_but_keeps_nan() {
    assert_eq!(axis_value(0.0, Scale::Log, 1e-6), 1e-6);
    assert_eq!(axis_value(-3.0, Scale::Log, 1e-6), 1e-6);
    assert_eq!(axis_value(0.5, Scale::Log, 1e-6), 0.5);
    assert!(axis_value(f64::NAN, Scale::Log, 1e-6).is_nan());
    assert_eq!(axis_value(-3.0, Scale::Linear, 1e-6), -3.0);
}

#[test]
fn non_finite_points_break_the_line() {
    let pts = [
        (0.0, 1.0),
        (1.0, f64::NAN),
        (2.0, 3.0),
        (3.0, 4.0),
        (4.0, f64::INFINITY),
    ];
    let runs = finite_runs(pts.into_iter(), 100);
    assert_eq!(runs, vec![vec![(0.0, 1.0)], vec![(2.0, 3.0), (3.0, 4.0)]]);
}

#[test]
fn thinning_keeps_an_isolated_peak_and_the_end_points() {
    let run: Vec<(f64, f64)> = (0..10_000)
        .map(|i| {
            (
                i as f64,
                if i == 777 {
                    50.0
                } else {
                    (i as f64 * 1e-3).sin()
                },
            )
        })
        .collect();
    let out = thin_min_max(&run, 100);
    assert!(out.len() <= 101, "{} points", out.len());
    assert!(out.contains(&(777.0, 50.0)));
    assert_eq!(out.first(), run.first());
    assert_eq!(out.last(), run.last());
    // order of x is preserved
    assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
}

#[test]
fn nice_steps_are_one_two_or_five_times_a_decade() {
    assert_eq!(nice_step(10.0, 5), 2.0);
    assert!((nice_step(0.37, 5) - 0.1).abs() < 1e-15);
    assert_eq!(nice_step(40.0, 8), 5.0);
    assert_eq!(decimals_for(5.0), 0);
    assert_eq!(decimals_for(0.05), 2);
}

#[test]
fn tick_text_uses_a_minus_sign_and_superscript_decades() {
    assert_eq!(linear_tick(-1.5, 1), "−1.5");
    assert_eq!(linear_tick(-0.0001, 2), "0.00");
    assert_eq!(linear_tick(95.36, 1), "95.4");
    assert_eq!(log_tick(1e-3), "10⁻³");
    assert_eq!(log_tick(100.0), "10²");
    assert_eq!(log_tick(1.0), "10⁰");
    assert_eq!(log_tick(1e-12), "10⁻¹²");
}

#[test]
fn compact_numbers_drop_needless_decimals() {
    assert_eq!(compact(400.0), "400");
    assert_eq!(compact(0.25), "0.25");
    assert_eq!(compact(1.23456), "1.235");
}
