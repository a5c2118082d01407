//! `--plots` writes figures a person reads at a glance, checked from their layout (the `class` /
//! `data-*` attributes `src/plots.rs` writes) against the CSV of the same run:
//! - legends never overlap a plot area, every drawn vertex lies inside its plot area;
//! - the axis ranges contain the data (read from the CSV, not from the SVG);
//! - each polyline passes within a quarter pixel of every sample (sub-pixel precision);
//! - a limit far from the data is named "off scale", 0 N always shows;
//! - every SVG renders to pixels (resvg) with its series' colours in its plot area;
//! - the figures in docs/figures/ (README, docs/results.md) are what `docs/figures/regenerate.sh` makes now.
//!
//! Set `TAUT_FIGURES_PNG=DIR` to also write the rendered PNGs into DIR.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-figs-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[derive(Debug, Clone, Copy)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }
    fn contains(&self, p: (f64, f64), tol: f64) -> bool {
        p.0 >= self.x - tol
            && p.0 <= self.x + self.w + tol
            && p.1 >= self.y - tol
            && p.1 <= self.y + self.h + tol
    }
}

/// (class, name, pixel vertices) of one drawn series or band.
type Drawn = (String, String, Vec<(f64, f64)>);

#[derive(Debug)]
struct Panel {
    /// Axis ranges: x0..x1, y0..y1.
    range: [f64; 4],
    area: Rect,
    /// name -> pixel vertices of the series (polylines) and bands (polygons) drawn in it.
    drawn: Vec<Drawn>,
}

impl Panel {
    fn px(&self, x: f64, y: f64) -> (f64, f64) {
        let [x0, x1, y0, y1] = self.range;
        (
            self.area.x + (x - x0) / (x1 - x0) * self.area.w,
            self.area.y + (y1 - y) / (y1 - y0) * self.area.h,
        )
    }
    fn series(&self, name: &str) -> &[(f64, f64)] {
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

struct Layout {
    panels: Vec<Panel>,
    legends: Vec<Rect>,
    texts: Vec<String>,
}

fn num(n: &roxmltree::Node, a: &str) -> f64 {
    n.attribute(a)
        .unwrap_or_else(|| panic!("no {a} on {:?}", n.tag_name()))
        .parse()
        .unwrap()
}

fn points(s: &str) -> Vec<(f64, f64)> {
    s.split_whitespace()
        .map(|p| {
            let (a, b) = p.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect()
}

fn layout(text: &str) -> Layout {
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
fn check_layout(file: &str, l: &Layout) {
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
            .any(|t| t.starts_with("scenario ") && t.contains(" · taut ") && t.contains("units: ")),
        "{file}: no small print with scenario, units, taut version and date in {:?}",
        l.texts
    );
}

/// Distance from `q` to the polyline `line`, px.
fn dist_to(line: &[(f64, f64)], q: (f64, f64)) -> f64 {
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
fn csv(path: &Path) -> HashMap<String, Vec<f64>> {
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

fn extent(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
        (a.min(x), b.max(x))
    })
}

fn assert_contains(file: &str, what: &str, range: (f64, f64), data: &[f64]) {
    let (lo, hi) = extent(data);
    assert!(
        range.0 <= lo && hi <= range.1,
        "{file}: axis {range:?} does not contain the {what} data [{lo}, {hi}]"
    );
}

fn run_plots(scenario: &str, tag: &str) -> (PathBuf, HashMap<String, Vec<f64>>) {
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

#[test]
fn run_plots_show_their_data_with_legends_off_the_data() {
    let (dir, c) = run_plots("paper_t1_line.toml", "t1");
    let figs = dir.join("figs");
    let expect: &[(&str, &[&str])] = &[
        (
            "envelope_acceleration.svg",
            &["ldd_sup(l)", "ldd_inf(l)", "planned ldd", "path coordinate l [m]"],
        ),
        ("envelope_speed.svg", &["ld_lim", "planned ld"]),
        (
            "displacement.svg",
            &[
                "x planned",
                "x actual",
                "y planned",
                "y actual",
                "time [s]",
                "position [m]",
            ],
        ),
        ("velocity.svg", &["xd planned", "yd actual", "velocity [m/s]"]),
        (
            "tracking_error.svg",
            &[
                "X (true TCP)",
                "Y (encoders, spread)",
                "true TCP error [mm]",
                "encoder-based error [mm]",
            ],
        ),
        (
            "tensions.svg",
            &[
                "cable 1",
                "cable 2",
                "cable 1 planned",
                "slack 0 N",
                "tension_max 200 N, off scale",
                "tension [N]",
            ],
        ),
        ("torques.svg", &["motor 1", "motor 2", "torque [N m]"]),
        ("sew.svg", &["X [m]", "Y [m]", "path (open dot: start)"]),
    ];
    let mut layouts = HashMap::new();
    for (file, labels) in expect {
        let text = std::fs::read_to_string(figs.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let l = layout(&text);
        check_layout(file, &l);
        assert!(
            l.texts.iter().any(|x| x.contains("paper_t1_line")),
            "{file}: names the scenario"
        );
        for want in *labels {
            assert!(
                l.texts.iter().any(|x| x == want),
                "{file}: no label {want:?} in {:?}",
                l.texts
            );
        }
        // compact coordinates: at most one decimal
        let doc = roxmltree::Document::parse(&text).unwrap();
        for n in doc.descendants().filter_map(|n| n.attribute("points")) {
            for v in n.split([' ', ',']) {
                assert!(
                    v.split('.').nth(1).is_none_or(|d| d.len() == 1),
                    "{file}: coordinate {v}"
                );
            }
        }
        layouts.insert(*file, l);
    }
    let t = &c["time_s"];
    // tensions: the axis holds every tension of the CSV and 0 N; the 200 N limit is not drawn
    let p = &layouts["tensions.svg"].panels[0];
    let yr = (p.range[2], p.range[3]);
    for col in [
        "tension1_n",
        "tension2_n",
        "planned_tension1_n",
        "planned_tension2_n",
    ] {
        assert_contains("tensions.svg", col, yr, &c[col]);
    }
    assert_contains("tensions.svg", "time", (p.range[0], p.range[1]), t);
    assert!(
        yr.0 < 0.0 && yr.1 < 100.0,
        "tensions.svg: scaled to the data, 0 N shown: {yr:?}"
    );
    let (_, hi) = extent(&c["tension1_n"]);
    assert!(
        hi > 0.6 * yr.1,
        "tensions.svg: the data fills the height: max {hi} of {yr:?}"
    );
    // every sample lies within a quarter pixel of its drawn line (sub-pixel, no staircase)
    for (i, name) in [(1, "cable 1"), (2, "cable 2")] {
        let line = p.series(name);
        assert!(line.len() < t.len(), "{name}: simplified polyline");
        for (k, (&tk, &v)) in t.iter().zip(&c[&format!("tension{i}_n")]).enumerate() {
            let d = dist_to(line, p.px(tk, v));
            assert!(
                d <= 0.25,
                "tensions.svg {name}: sample {k} ({tk} s, {v} N) is {d} px off its line"
            );
        }
    }
    // tracking error: panel 0 the true TCP error, panel 1 the encoder-based error, each scaled
    let e = &layouts["tracking_error.svg"].panels;
    assert_eq!(e.len(), 2);
    for axis in ["x", "y"] {
        let tr: Vec<f64> = c[&format!("planned_{axis}_m")]
            .iter()
            .zip(&c[&format!("true_{axis}_m")])
            .map(|(a, b)| 1e3 * (a - b))
            .collect();
        let en: Vec<f64> = c[&format!("planned_{axis}_m")]
            .iter()
            .zip(&c[&format!("encoder_{axis}_m")])
            .map(|(a, b)| 1e3 * (a - b))
            .collect();
        assert_contains(
            "tracking_error.svg",
            "true error",
            (e[0].range[2], e[0].range[3]),
            &tr,
        );
        assert_contains(
            "tracking_error.svg",
            "encoder error",
            (e[1].range[2], e[1].range[3]),
            &en,
        );
        // the true error fills its own panel: not buried under the encoder noise
        let (lo, hi) = extent(&tr);
        assert!(
            hi - lo > 0.3 * (e[0].range[3] - e[0].range[2]),
            "true error flattened"
        );
    }
    // displacement and the envelope: axis ranges contain the CSV and the drawn curves
    let d = &layouts["displacement.svg"].panels[0];
    for col in ["planned_x_m", "planned_y_m", "true_x_m", "true_y_m"] {
        assert_contains("displacement.svg", col, (d.range[2], d.range[3]), &c[col]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_limit_near_the_data_is_drawn() {
    // the too-fast T1 slacks: tensions reach the 200 N limit, which is then on scale
    let dir = tmp("fast");
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(root().join("scenarios/paper_t1_too_fast.toml"))
        .arg("--plots")
        .arg(&dir)
        .arg("--csv")
        .arg(dir.join("ticks.csv"))
        .output()
        .unwrap();
    assert!(
        dir.join("tensions.svg").exists(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = csv(&dir.join("ticks.csv"));
    let text = std::fs::read_to_string(dir.join("tensions.svg")).unwrap();
    let l = layout(&text);
    check_layout("too fast tensions.svg", &l);
    let p = &l.panels[0];
    let cols = [
        "tension1_n",
        "tension2_n",
        "planned_tension1_n",
        "planned_tension2_n",
    ];
    let all: Vec<f64> = cols.iter().flat_map(|k| c[*k].iter().copied()).collect();
    let (lo, hi) = extent(&all);
    let lo = lo.min(0.0);
    let has_max_line = text.contains(r#"class="limit" data-name="tension_max""#);
    assert_eq!(
        has_max_line,
        200.0 <= hi + (hi - lo),
        "tension_max drawn iff within one data span of [{lo}, {hi}] N"
    );
    assert!(
        text.contains(r#"class="limit" data-name="slack""#),
        "0 N always shows"
    );
    for col in ["tension1_n", "tension2_n"] {
        assert_contains("too fast tensions.svg", col, (p.range[2], p.range[3]), &c[col]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Render `svg` to pixels with the system's fonts.
fn render(svg: &str) -> resvg::tiny_skia::Pixmap {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = resvg::usvg::Tree::from_str(svg, &opt).expect("usvg parses the figure");
    let size = tree.size().to_int_size();
    let mut pix = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).expect("non-empty figure");
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pix.as_mut());
    pix
}

fn hex(c: &str) -> [u8; 3] {
    let v = u32::from_str_radix(c.trim_start_matches('#'), 16).unwrap();
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// Every solid series' stroke colour is found in the pixels of its plot area, and the title
/// and small print are drawn (dark pixels above the first plot area).
fn check_render(file: &str, text: &str, png_dir: Option<&Path>) {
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
        if n.attribute("stroke-dasharray").is_some() {
            continue;
        }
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
                if (0..3).all(|k| (p[k] as i32 - want[k] as i32).abs() <= 12) {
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

#[test]
fn every_figure_renders_to_pixels() {
    let png = std::env::var("TAUT_FIGURES_PNG").ok().map(PathBuf::from);
    if let Some(d) = &png {
        std::fs::create_dir_all(d).unwrap();
    }
    let dir = tmp("render");
    for sc in [
        "paper_t1_line.toml",
        "paper_t2_circle.toml",
        "point_mass_4cable_circle.toml",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_taut"))
            .arg("run")
            .arg(root().join("scenarios").join(sc))
            .arg("--plots")
            .arg(dir.join(sc))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        for e in std::fs::read_dir(dir.join(sc)).unwrap() {
            let p = e.unwrap().path();
            let file = format!("{}_{}", &sc[..8], p.file_name().unwrap().to_string_lossy());
            let text = std::fs::read_to_string(&p).unwrap();
            if sc.starts_with("point_mass") {
                // the planar family's figures: the same layout rules (legends off the data)
                check_layout(&file, &layout(&text));
            }
            check_render(&file, &text, png.as_deref());
        }
    }
    for e in std::fs::read_dir(root().join("docs/figures")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "svg") {
            let text = std::fs::read_to_string(&p).unwrap();
            let file = format!("readme_{}", p.file_name().unwrap().to_string_lossy());
            check_layout(&file, &layout(&text));
            check_render(&file, &text, png.as_deref());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The SVG without its small print (the date changes from day to day).
fn without_small_print(s: &str) -> String {
    s.lines()
        .filter(|l| !l.contains(r#"class="smallprint""#))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_readme_figures_are_current() {
    let dir = tmp("readme");
    let out = Command::new("bash")
        .arg(root().join("docs/figures/regenerate.sh"))
        .arg(&dir)
        .env("TAUT", env!("CARGO_BIN_EXE_taut"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let committed = std::fs::read_to_string(root().join("docs/figures").join(&name))
            .unwrap_or_else(|e| panic!("docs/figures/{name}: {e}"));
        let fresh = std::fs::read_to_string(&p).unwrap();
        assert!(
            without_small_print(&committed) == without_small_print(&fresh),
            "docs/figures/{name} is stale: run `bash docs/figures/regenerate.sh` and commit the result"
        );
        n += 1;
    }
    assert_eq!(n, 6, "the README and docs/results.md show six figures");
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let results = std::fs::read_to_string(root().join("docs/results.md")).unwrap();
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            readme.contains(&format!("docs/figures/{name}"))
                || results.contains(&format!("](figures/{name})")),
            "neither the README nor docs/results.md shows {name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
