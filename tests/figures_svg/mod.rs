//! Reading the figures back: the layout of an SVG from the `class` / `data-*` attributes
//! `src/plots/` writes (panels, their axis ranges, series, bands, limit lines and marks,
//! legends, texts), the checks every figure passes, the CSV of a run, and rendering to pixels.

#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-figs-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[derive(Debug, Clone, Copy)]
pub struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }
    pub fn contains(&self, p: (f64, f64), tol: f64) -> bool {
        p.0 >= self.x - tol
            && p.0 <= self.x + self.w + tol
            && p.1 >= self.y - tol
            && p.1 <= self.y + self.h + tol
    }
}

/// (class, name, pixel vertices) of one drawn series or band.
pub type Drawn = (String, String, Vec<(f64, f64)>);

/// A reference line drawn in a panel: a limit (horizontal) or a mark (vertical).
#[derive(Debug, Clone)]
pub struct Rule {
    pub class: String,
    pub name: String,
    pub value: f64,
    pub stroke: String,
    pub dash: Option<String>,
    /// x1, y1, x2, y2, px.
    pub at: [f64; 4],
}

#[derive(Debug)]
pub struct Panel {
    /// Axis ranges: x0..x1, y0..y1.
    pub range: [f64; 4],
    pub area: Rect,
    /// name -> pixel vertices of the series (polylines) and bands (polygons) drawn in it.
    pub drawn: Vec<Drawn>,
    /// The reference lines drawn in it: limits (horizontal) and marks (vertical).
    pub rules: Vec<Rule>,
}

impl Panel {
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        let [x0, x1, y0, y1] = self.range;
        (
            self.area.x + (x - x0) / (x1 - x0) * self.area.w,
            self.area.y + (y1 - y) / (y1 - y0) * self.area.h,
        )
    }
    pub fn series(&self, name: &str) -> &[(f64, f64)] {
        &self
            .drawn
            .iter()
            .find(|d| d.1 == name)
            .unwrap_or_else(|| {
                panic!(
                    "no series {name:?} in {:?}",
                    self.drawn.iter().map(|d| &d.1).collect::<Vec<_>>()
                )
            })
            .2
    }
}

pub struct Layout {
    pub panels: Vec<Panel>,
    pub legends: Vec<Rect>,
    pub texts: Vec<String>,
}

pub fn num(n: &roxmltree::Node, a: &str) -> f64 {
    n.attribute(a)
        .unwrap_or_else(|| panic!("no {a} on {:?}", n.tag_name()))
        .parse()
        .unwrap()
}

pub fn points(s: &str) -> Vec<(f64, f64)> {
    s.split_whitespace()
        .map(|p| {
            let (a, b) = p.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect()
}

pub fn layout(text: &str) -> Layout {
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("not well-formed XML: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let has = |n: &roxmltree::Node, c: &str| n.attribute("class") == Some(c);
    let panels = doc
        .descendants()
        .filter(|n| has(n, "panel"))
        .map(|g| Panel {
            range: ["data-x0", "data-x1", "data-y0", "data-y1"].map(|a| num(&g, a)),
            area: Rect {
                x: num(&g, "data-left"),
                y: num(&g, "data-top"),
                w: num(&g, "data-width"),
                h: num(&g, "data-height"),
            },
            drawn: g
                .descendants()
                .filter(|n| has(n, "series") || has(n, "band"))
                .map(|n| {
                    (
                        n.attribute("class").unwrap().to_string(),
                        n.attribute("data-name").unwrap_or("").to_string(),
                        points(n.attribute("points").unwrap()),
                    )
                })
                .collect(),
            rules: g
                .descendants()
                .filter(|n| has(n, "limit") || has(n, "mark"))
                .map(|n| Rule {
                    class: n.attribute("class").unwrap().to_string(),
                    name: n.attribute("data-name").unwrap_or("").to_string(),
                    value: num(&n, "data-value"),
                    stroke: n.attribute("stroke").unwrap_or("").to_string(),
                    dash: n.attribute("stroke-dasharray").map(String::from),
                    at: [num(&n, "x1"), num(&n, "y1"), num(&n, "x2"), num(&n, "y2")],
                })
                .collect(),
        })
        .collect();
    let legends = doc
        .descendants()
        .filter(|n| has(n, "legend-box"))
        .map(|n| Rect {
            x: num(&n, "x"),
            y: num(&n, "y"),
            w: num(&n, "width"),
            h: num(&n, "height"),
        })
        .collect();
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect();
    Layout {
        panels,
        legends,
        texts,
    }
}

/// The checks every figure passes, whatever it shows.
pub fn check_layout(file: &str, l: &Layout) {
    assert!(!l.panels.is_empty(), "{file}: no panel");
    assert!(!l.legends.is_empty(), "{file}: no legend");
    for (i, p) in l.panels.iter().enumerate() {
        let [x0, x1, y0, y1] = p.range;
        assert!(x1 > x0 && y1 > y0, "{file}: panel {i}: empty range {:?}", p.range);
        for g in &l.legends {
            assert!(
                !g.overlaps(&p.area),
                "{file}: legend {g:?} overlaps plot area {:?}",
                p.area
            );
        }
        assert!(!p.drawn.is_empty(), "{file}: panel {i} draws nothing");
        for (class, name, pts) in &p.drawn {
            for q in pts {
                assert!(
                    p.area.contains(*q, 1.0),
                    "{file}: {class} {name:?} vertex {q:?} outside {:?}",
                    p.area
                );
                for g in &l.legends {
                    assert!(
                        !g.contains(*q, 0.0),
                        "{file}: {name:?} vertex {q:?} under the legend {g:?}"
                    );
                }
            }
        }
    }
    assert!(
        l.texts
            .iter()
            .any(|t| t.starts_with("scenario ") && t.contains(" · taut ") && t.contains(" · units: ")),
        "{file}: no small print with scenario, units, taut version and date in {:?}",
        l.texts
    );
    for t in &l.texts {
        assert!(
            !t.contains("units: ·") && !t.contains("units:  "),
            "{file}: empty units in {t:?}"
        );
        // units in brackets, as everywhere: "tension [N]", never "tension (N)"
        for u in ["N", "s", "m", "mm", "m/s", "N m", "rad"] {
            assert!(
                !t.contains(&format!("({u})")),
                "{file}: unit in parentheses in {t:?}"
            );
        }
    }
    // reference lines: inside their plot area, at their value on the axis
    for p in &l.panels {
        for r in &p.rules {
            let [x1, y1, x2, y2] = r.at;
            for q in [(x1, y1), (x2, y2)] {
                assert!(
                    p.area.contains(q, 0.5),
                    "{file}: {} {:?} outside {:?}",
                    r.class,
                    r.name,
                    p.area
                );
            }
            let at = if r.class == "mark" {
                (p.px(r.value, p.range[2]).0 - x1).abs().max((x2 - x1).abs())
            } else {
                (p.px(p.range[0], r.value).1 - y1).abs().max((y2 - y1).abs())
            };
            assert!(
                at <= 0.1,
                "{file}: {} {:?} is {at} px off its value",
                r.class,
                r.name
            );
        }
    }
}

/// Distance from `q` to the polyline `line`, px.
pub fn dist_to(line: &[(f64, f64)], q: (f64, f64)) -> f64 {
    if line.len() == 1 {
        return ((q.0 - line[0].0).powi(2) + (q.1 - line[0].1).powi(2)).sqrt();
    }
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let n = dx * dx + dy * dy;
            let t = if n > 0.0 {
                (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / n).clamp(0.0, 1.0)
            } else {
                0.0
            };
            ((q.0 - a.0 - t * dx).powi(2) + (q.1 - a.1 - t * dy).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Columns of a CSV by header name.
pub fn csv(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: HashMap<String, Vec<f64>> = head.iter().map(|h| (h.clone(), Vec::new())).collect();
    for line in lines {
        for (h, v) in head.iter().zip(line.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().unwrap_or(f64::NAN));
        }
    }
    cols
}

pub fn extent(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
        (a.min(x), b.max(x))
    })
}

pub fn assert_contains(file: &str, what: &str, range: (f64, f64), data: &[f64]) {
    let (lo, hi) = extent(data);
    assert!(
        range.0 <= lo && hi <= range.1,
        "{file}: axis {range:?} does not contain the {what} data [{lo}, {hi}]"
    );
}

pub fn run_plots(scenario: &str, tag: &str) -> (PathBuf, HashMap<String, Vec<f64>>) {
    let dir = tmp(tag);
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios").join(scenario))
        .arg("--plots")
        .arg(dir.join("figs"))
        .arg("--csv")
        .arg(dir.join("ticks.csv"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cols = csv(&dir.join("ticks.csv"));
    (dir, cols)
}

/// Render `svg` to pixels with the system's fonts.
pub fn render(svg: &str) -> resvg::tiny_skia::Pixmap {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = resvg::usvg::Tree::from_str(svg, &opt).expect("usvg parses the figure");
    let size = tree.size().to_int_size();
    let mut pix = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).expect("non-empty figure");
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pix.as_mut());
    pix
}

pub fn hex(c: &str) -> [u8; 3] {
    let v = u32::from_str_radix(c.trim_start_matches('#'), 16).unwrap();
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// Every series' stroke colour is found in the pixels of its plot area (a plan hidden under its
/// actual line would not be), and the title is drawn (dark pixels above the first plot area).
pub fn check_render(file: &str, text: &str, png_dir: Option<&Path>) {
    let pix = render(text);
    if let Some(d) = png_dir {
        pix.save_png(d.join(file.replace(".svg", ".png"))).unwrap();
    }
    let (w, h, rgba) = (pix.width(), pix.height(), pix.data());
    let px = |x: u32, y: u32| {
        let i = 4 * (y as usize * w as usize + x as usize);
        [rgba[i], rgba[i + 1], rgba[i + 2]]
    };
    let doc = roxmltree::Document::parse(text).unwrap();
    let l = layout(text);
    for n in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
    {
        // a dashed line (the plan, light and narrow on top of the actual one) is anti-aliased
        // over its neighbours: its colour within a wider tolerance, but still its own
        let tol = if n.attribute("stroke-dasharray").is_some() {
            30
        } else {
            12
        };
        let want = hex(n.attribute("stroke").unwrap());
        let name = n.attribute("data-name").unwrap_or("");
        let area = l
            .panels
            .iter()
            .find(|p| p.drawn.iter().any(|d| d.1 == name))
            .unwrap()
            .area;
        let mut found = 0;
        for y in area.y as u32..(area.y + area.h) as u32 {
            for x in area.x as u32..(area.x + area.w) as u32 {
                let p = px(x.min(w - 1), y.min(h - 1));
                if (0..3).all(|k| (p[k] as i32 - want[k] as i32).abs() <= tol) {
                    found += 1;
                }
            }
        }
        assert!(
            found > 20,
            "{file}: series {name:?} ({want:?}) drawn in {found} pixels only"
        );
    }
    let top = l.panels[0].area.y.min(l.legends[0].y) as u32;
    let dark = (0..top)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| px(x, y).iter().all(|&v| v < 100))
        .count();
    assert!(
        dark > 100,
        "{file}: no title drawn ({dark} dark pixels above the plot)"
    );
}
