//! SVG structure: axis labels and legend names as text, one `<polyline>` per agent series per
//! panel, one marker per study point, large teams drawn as a labelled subset.

mod common;
use common::{circles_with, out_dir, paper_like, polylines_with};
use synctrack_report::{
    FigureOptions, Labels, LinePlot, PALETTE, Panel, Series, agent_colour, altitude_figure,
    error_comparison_figure, internal_figure, line_figure, weights_figure,
};

fn render(name: &str, f: impl Fn(&std::path::Path, &std::path::Path)) -> String {
    let dir = out_dir(name);
    let (png, svg) = (
        dir.join(format!("{name}.png")),
        dir.join(format!("{name}.svg")),
    );
    f(&png, &svg);
    assert!(png.exists());
    std::fs::read_to_string(svg).unwrap()
}

#[test]
fn internal_figure_has_unit_labels_a_legend_and_one_line_per_helicopter() {
    let tr = paper_like(3);
    let svg = render("svg-internal", |p, s| {
        internal_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    for text in [
        "rotor speed η (rad/s)",
        "time t (s)",
        "helicopter 1",
        "helicopter 2",
        "helicopter 3",
    ] {
        assert!(svg.contains(text), "missing text {text}");
    }
    for i in 1..=3 {
        assert_eq!(polylines_with(&svg, agent_colour(i)), 1, "helicopter {i}");
    }
}

#[test]
fn altitude_figure_draws_each_helicopter_in_both_panels() {
    let tr = paper_like(4);
    let svg = render("svg-altitude", |p, s| {
        altitude_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    for text in [
        "altitude y (m)",
        "|y_i − y_d| (m)",
        "desired y_d",
        "helicopter 4",
    ] {
        assert!(svg.contains(text), "missing text {text}");
    }
    // the offsets c_i e^{-t} never vanish, so every error curve is one unbroken line
    for i in 1..=4 {
        assert_eq!(polylines_with(&svg, agent_colour(i)), 2, "helicopter {i}");
    }
}

#[test]
fn weights_figure_keeps_the_hat_in_svg_and_can_drop_the_phi_panel() {
    let tr = paper_like(2);
    let both = render("svg-weights", |p, s| {
        weights_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    assert!(both.contains("‖θ\u{302}_i‖") && both.contains("φ\u{302}_i"));
    assert_eq!(polylines_with(&both, agent_colour(1)), 2);
    let opts = FigureOptions {
        show_phi: false,
        ..FigureOptions::default()
    };
    let one = render("svg-weights-theta", |p, s| {
        weights_figure(&tr, &opts, p, s).unwrap()
    });
    assert!(!one.contains("φ\u{302}_i"));
    assert_eq!(polylines_with(&one, agent_colour(1)), 1);
}

#[test]
fn generic_labels_replace_the_helicopter_units() {
    let tr = paper_like(2);
    let opts = FigureOptions::default().with_labels(Labels::generic());
    let svg = render("svg-generic", |p, s| {
        altitude_figure(&tr, &opts, p, s).unwrap()
    });
    assert!(svg.contains("output y") && svg.contains("agent 2"));
    assert!(!svg.contains("altitude y (m)") && !svg.contains("helicopter"));
}

#[test]
fn large_team_is_drawn_as_an_evenly_spaced_subset_without_per_agent_legend() {
    let tr = paper_like(120);
    let opts = FigureOptions::default();
    let svg = render("svg-many", |p, s| {
        internal_figure(&tr, &opts, p, s).unwrap()
    });
    // 40 of 120 drawn (the default max_plotted_agents), each one thin polyline; the palette's
    // ten colours repeat, so count all thin coloured lines
    let thin = svg.matches("stroke-width=\"1\" points=").count();
    let black_thin = svg
        .split("<polyline")
        .filter(|e| e.contains("stroke=\"#000000\"") && e.contains("stroke-width=\"1\""))
        .count();
    assert_eq!(thin - black_thin, opts.max_plotted_agents);
    assert!(!svg.contains("helicopter 2\n") && !svg.contains("helicopter 60\n"));
    assert!(svg.contains("120 helicopters") && svg.contains("40 drawn, evenly spaced"));
}

#[test]
fn comparison_labels_each_run_and_breaks_a_diverged_run_at_nan() {
    let good = paper_like(3);
    let mut bad = paper_like(3);
    for k in 2000..bad.len() {
        bad.agents[1].y[k] = f64::NAN; // diverged at t = 20 s
    }
    let runs = [("full controller", &good), ("without NN", &bad)];
    let svg = render("svg-compare", |p, s| {
        error_comparison_figure(&runs, &FigureOptions::default(), p, s).unwrap()
    });
    assert!(svg.contains("full controller") && svg.contains("without NN"));
    assert!(svg.contains("max_i |y_i − y_d| (m)"));
    assert_eq!(polylines_with(&svg, PALETTE[0]), 1);
    assert_eq!(polylines_with(&svg, PALETTE[1]), 1);
}

#[test]
fn study_figure_draws_one_marker_per_point_on_log_axes() {
    let x = vec![1.0, 2.0, 5.0, 10.0, 20.0];
    let y = vec![0.5, 0.11, 0.021, 0.0048, 0.0013];
    let plot = LinePlot::single(
        Panel::new("gain k", "max error (m)")
            .log_x()
            .log_y()
            .with(Series::markers("k sweep", x, y, PALETTE[2])),
    )
    .titled("Gain study");
    let svg = render("svg-study", |p, s| {
        line_figure(&plot, &FigureOptions::default(), p, s).unwrap()
    });
    // five data markers and one in the legend
    assert_eq!(circles_with(&svg, PALETTE[2]), 6);
    assert_eq!(polylines_with(&svg, PALETTE[2]), 1);
    assert!(svg.contains("gain k") && svg.contains("Gain study") && svg.contains("\n10⁻³\n"));
}

#[test]
fn recorded_subset_is_labelled_and_coloured_by_follower_id() {
    let full = paper_like(7);
    let mut tr = synctrack_sim::Trace::with_agent_ids(vec![2, 7]);
    tr.t = full.t.clone();
    tr.y_d = full.y_d.clone();
    tr.agents = vec![full.agents[1].clone(), full.agents[6].clone()];
    let svg = render("svg-subset", |p, s| {
        internal_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    assert!(svg.contains("helicopter 2") && svg.contains("helicopter 7"));
    assert!(!svg.contains("helicopter 1\n"));
    assert_eq!(polylines_with(&svg, agent_colour(7)), 1);
    assert_eq!(polylines_with(&svg, agent_colour(1)), 0);
}

#[test]
fn ten_helicopters_get_ten_distinct_colours() {
    let tr = paper_like(10);
    let svg = render("svg-ten", |p, s| {
        altitude_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    let mut seen = std::collections::HashSet::new();
    for i in 1..=10 {
        assert!(
            seen.insert(agent_colour(i)),
            "colour of helicopter {i} repeats"
        );
        assert_eq!(polylines_with(&svg, agent_colour(i)), 2, "helicopter {i}");
        assert!(svg.contains(&format!("helicopter {i}\n")));
    }
}

#[test]
fn large_team_error_panel_adds_the_team_maximum() {
    let tr = paper_like(120);
    let svg = render("svg-many-altitude", |p, s| {
        altitude_figure(&tr, &FigureOptions::default(), p, s).unwrap()
    });
    assert!(svg.contains("max over all 120 helicopters"));
    // the team maximum is one black line of width 2 (the y_d line is dashed: many short pieces)
    let black_wide = svg
        .split("<polyline")
        .filter(|e| {
            e.contains("stroke=\"#000000\" stroke-width=\"2\"") && e.matches(',').count() > 100
        })
        .count();
    assert_eq!(black_wide, 1);
}
