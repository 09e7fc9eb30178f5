//! Figs. 2-5 from a paper-like synthetic run: the files `interfaces.md` promises, at the
//! requested size, mostly white, with every helicopter's colour present.

mod common;
use common::{Image, out_dir, paper_like};
use synctrack_report::{PAPER_FIGURES, agent_colour, write_paper_figures};

#[test]
fn write_paper_figures_writes_the_eight_promised_files() {
    let dir = out_dir("paper");
    let written = write_paper_figures(&paper_like(6), &dir).unwrap();
    let mut expected = Vec::new();
    for stem in PAPER_FIGURES {
        expected.push(dir.join(format!("{stem}.png")));
        expected.push(dir.join(format!("{stem}.svg")));
    }
    assert_eq!(written, expected);
    let names: Vec<_> = PAPER_FIGURES.to_vec();
    assert_eq!(
        names,
        [
            "fig2_altitude",
            "fig3_control",
            "fig4_weights",
            "fig5_internal"
        ]
    );
    for p in &written {
        assert!(
            std::fs::metadata(p).unwrap().len() > 1000,
            "{} is nearly empty",
            p.display()
        );
    }
    for stem in PAPER_FIGURES {
        let img = Image::read(&dir.join(format!("{stem}.png")));
        assert_eq!((img.width, img.height), (1200, 800));
        let white = img.count(synctrack_report::Rgb::WHITE);
        assert!(
            white * 2 > img.width * img.height,
            "{stem}: background should dominate"
        );
        for i in 1..=6 {
            assert!(
                img.count(agent_colour(i)) > 200,
                "{stem}: helicopter {i} not drawn"
            );
        }
    }
}
