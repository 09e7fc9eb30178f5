//! Shared helpers of the integration tests: synthetic traces with known shapes, PNG decoding
//! and pixel counting, SVG element counting.
#![allow(dead_code)]

use std::path::PathBuf;
use synctrack_report::Rgb;
use synctrack_sim::Trace;

/// A fresh output folder under cargo's per-target temp dir.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("report-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A paper-like run of `n` followers over 40 s at 10 ms: y_d = 5.5 − 0.5 sin t (m);
/// y_i = y_d + c_i e^{−t} with offsets c_i spread over [−1.2, 1.9] m; inputs decaying to the
/// trim 75.6 mrad; ‖θ̂_i‖ rising to i/n; φ̂_i rising to 0.5 i/n; η_i settling at 95.36 rad/s.
pub fn paper_like(n: usize) -> Trace {
    let names = vec!["theta_norm".to_string(), "phi_hat".to_string()];
    let mut tr = Trace::with_layout((1..=n).collect(), 1, names);
    tr.u_limit = Some(400.0);
    for k in 0..=4000 {
        let t = k as f64 * 0.01;
        tr.t.push(t);
        let yd = 5.5 - 0.5 * t.sin();
        tr.y_d.push(yd);
        for (j, a) in tr.agents.iter_mut().enumerate() {
            let i = (j + 1) as f64;
            let c = -1.2 + 3.1 * j as f64 / (n.max(2) - 1) as f64;
            let e = (-t).exp();
            a.y.push(yd + c * e);
            a.u.push(
                75.6 - 300.0 * c / 1.9 * (-2.0 * t).exp() * (3.0 * t).cos() + 2.0 * (t + i).sin(),
            );
            a.s.push(c * e);
            a.diagnostics[0].push(i / n as f64 * (1.0 - (-t / 4.0).exp()));
            a.diagnostics[1].push(0.5 * i / n as f64 * (1.0 - (-t / 8.0).exp()));
            a.eta[0].push(95.3567 + 0.04 * c * e + 0.01 * (t + i).sin());
        }
    }
    tr
}

/// A decoded RGB image.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Image {
    pub fn read(path: &std::path::Path) -> Image {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(
            info.color_type,
            png::ColorType::Rgb,
            "plotters writes 8-bit RGB"
        );
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgb: buf,
        }
    }

    pub fn pixel(&self, x: usize, y: usize) -> Rgb {
        let k = 3 * (y * self.width + x);
        Rgb(self.rgb[k], self.rgb[k + 1], self.rgb[k + 2])
    }

    /// Pixels of exactly this colour in rows `rows`.
    pub fn count_in_rows(&self, c: Rgb, rows: std::ops::Range<usize>) -> usize {
        rows.map(|y| (0..self.width).filter(|&x| self.pixel(x, y) == c).count())
            .sum()
    }

    pub fn count(&self, c: Rgb) -> usize {
        self.count_in_rows(c, 0..self.height)
    }

    /// Per row, the pixels of exactly this colour.
    pub fn row_counts(&self, c: Rgb) -> Vec<usize> {
        (0..self.height)
            .map(|y| (0..self.width).filter(|&x| self.pixel(x, y) == c).count())
            .collect()
    }
}

/// The `#RRGGBB` plotters writes for a colour.
pub fn hex(c: Rgb) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// `<polyline>` elements stroked with this colour.
pub fn polylines_with(svg: &str, c: Rgb) -> usize {
    let stroke = format!("stroke=\"{}\"", hex(c));
    svg.split("<polyline")
        .skip(1)
        .filter(|el| el.split('>').next().unwrap_or("").contains(&stroke))
        .count()
}

/// `<circle>` elements filled with this colour.
pub fn circles_with(svg: &str, c: Rgb) -> usize {
    let fill = format!("fill=\"{}\"", hex(c));
    svg.split("<circle")
        .skip(1)
        .filter(|el| el.split('>').next().unwrap_or("").contains(&fill))
        .count()
}
