//! Bad input gives a typed error naming the file, never a panic.

mod common;
use common::{out_dir, paper_like};
use synctrack_report::{
    FigureOptions, LinePlot, PALETTE, Panel, ReportError, Series, altitude_figure, control_figure,
    internal_figure, line_figure, write_paper_figures,
};
use synctrack_sim::Trace;

#[test]
fn empty_trace_is_rejected_naming_the_figure() {
    let dir = out_dir("err-empty");
    let png = dir.join("fig2_altitude.png");
    let err = altitude_figure(
        &Trace::new(3),
        &FigureOptions::default(),
        &png,
        &dir.join("a.svg"),
    )
    .unwrap_err();
    assert!(matches!(err, ReportError::InvalidData { .. }), "{err:?}");
    let text = err.to_string();
    assert!(
        text.contains("fig2_altitude.png") && text.contains("no samples"),
        "{text}"
    );
    assert!(!png.exists());
}

#[test]
fn short_column_is_named_with_its_agent() {
    let mut tr = paper_like(3);
    tr.agents[1].eta[0].truncate(10);
    let dir = out_dir("err-ragged");
    let err = internal_figure(
        &tr,
        &FigureOptions::default(),
        &dir.join("e.png"),
        &dir.join("e.svg"),
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("eta_2") && text.contains("10 samples") && text.contains("4001"),
        "{text}"
    );
    // the other figures do not need eta and still draw
    control_figure(
        &tr,
        &FigureOptions::default(),
        &dir.join("u.png"),
        &dir.join("u.svg"),
    )
    .unwrap();
}

#[test]
fn missing_output_folder_is_a_draw_error_naming_the_file() {
    let dir = out_dir("err-nofolder");
    let png = dir.join("absent").join("f.png");
    let svg = dir.join("absent").join("f.svg");
    let err = internal_figure(&paper_like(2), &FigureOptions::default(), &png, &svg).unwrap_err();
    assert!(matches!(err, ReportError::Draw { .. }), "{err:?}");
    assert!(err.to_string().contains("absent"), "{err}");
}

#[test]
fn out_of_range_options_name_the_field() {
    let dir = out_dir("err-options");
    for (opts, field) in [
        (
            FigureOptions {
                font_size: 2,
                ..FigureOptions::default()
            },
            "font_size",
        ),
        (
            FigureOptions {
                log_floor: 0.0,
                ..FigureOptions::default()
            },
            "log_floor",
        ),
        (FigureOptions::default().with_size(10, 800), "width"),
    ] {
        let err = internal_figure(
            &paper_like(1),
            &opts,
            &dir.join("x.png"),
            &dir.join("x.svg"),
        )
        .unwrap_err();
        assert!(
            matches!(err, ReportError::InvalidOptions { field: f, .. } if f == field),
            "{err:?}"
        );
    }
}

#[test]
fn paper_figures_into_a_file_path_is_an_io_error_naming_it() {
    let dir = out_dir("err-io");
    let file = dir.join("not-a-folder");
    std::fs::write(&file, "x").unwrap();
    let err = write_paper_figures(&paper_like(1), &file).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("not-a-folder"));
}

#[test]
fn plot_without_finite_data_or_with_ragged_series_is_invalid() {
    let dir = out_dir("err-plot");
    let (png, svg) = (dir.join("p.png"), dir.join("p.svg"));
    let nan = LinePlot::single(Panel::new("x", "y").with(Series::line(
        "a",
        vec![0.0, 1.0],
        vec![f64::NAN; 2],
        PALETTE[0],
    )));
    let err = line_figure(&nan, &FigureOptions::default(), &png, &svg).unwrap_err();
    assert!(err.to_string().contains("no finite data"), "{err}");
    let ragged = LinePlot::single(Panel::new("x", "y").with(Series::line(
        "a",
        vec![0.0, 1.0],
        vec![1.0],
        PALETTE[0],
    )));
    let err = line_figure(&ragged, &FigureOptions::default(), &png, &svg).unwrap_err();
    assert!(
        err.to_string().contains("2 x values but 1 y values"),
        "{err}"
    );
    let empty = LinePlot::default();
    assert!(line_figure(&empty, &FigureOptions::default(), &png, &svg).is_err());
}

#[test]
fn degenerate_layouts_do_not_panic() {
    let dir = out_dir("err-degenerate");
    let (png, svg) = (dir.join("d.png"), dir.join("d.svg"));
    // twenty panels on the smallest canvas, single points, a log x axis through t = 0
    let mut plot = LinePlot::default();
    for k in 0..20 {
        plot.panels
            .push(Panel::new("t", "y").log_x().with(Series::line(
                format!("s{k}"),
                vec![0.0, 1.0],
                vec![k as f64, 1.0],
                PALETTE[0],
            )));
    }
    let opts = FigureOptions::default().with_size(200, 150);
    if let Err(e) = line_figure(&plot, &opts, &png, &svg) {
        assert!(
            e.to_string().contains("d.png") || e.to_string().contains("d.svg"),
            "{e}"
        );
    }
    let one = LinePlot::single(Panel::new("x", "y").log_y().with(Series::line(
        "p",
        vec![3.0],
        vec![0.0],
        PALETTE[1],
    )));
    line_figure(&one, &FigureOptions::default(), &png, &svg).unwrap();
}
