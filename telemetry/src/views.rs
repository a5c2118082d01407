//! taut's views: the scene, the log and every plot, with what each plot shows, its legend entries
//! and its data extent, laid out as the tree [`crate::blueprint`] sends.

use crate::blueprint::{Node, ViewSpec};
use crate::extent::Extent;
use crate::fit::{fit, Fit, GRID_PLOT_PX, WIDE_PLOT_PX};
use crate::layout::*;
use crate::styles::Names;
use re_sdk_types::blueprint::components::ContainerKind;
use std::collections::BTreeMap;

/// The plotted series: names (legend entries) and data extent of every series entity.
#[derive(Debug, Default)]
pub(crate) struct Plots {
    pub(crate) names: Names,
    pub(crate) extents: BTreeMap<&'static str, Extent>,
}

impl Plots {
    /// Add the values of `entity` at `x` (time, or the path coordinate) to its extent.
    pub(crate) fn push(&mut self, entity: &'static str, x: f64, values: impl IntoIterator<Item = f64>) {
        self.extents.entry(entity).or_default().push(x, values);
    }
}

/// What the layout needs beyond the plotted data.
#[derive(Debug, Clone)]
pub(crate) struct Notes {
    /// The path unit, m or rad.
    pub(crate) unit: String,
    /// The tension limit lines drawn, N, and the title's note on the limits left off scale.
    pub(crate) tension_lines: Vec<f64>,
    pub(crate) tension_note: String,
    /// The motor torque limit lines, N m (`+u, -u` per distinct limit).
    pub(crate) torque_limits: Vec<f64>,
    /// The torques expected before the run (static: `r T` over the planned tensions), N m.
    pub(crate) torque_expected: (f64, f64),
    /// A rigid body's run (a free body, or a body on a chain): the orientation plots.
    pub(crate) body: bool,
    /// A point payload's plan: the path envelopes and tension rows against `l` (tab "vs l").
    pub(crate) envelopes: bool,
    /// A passive chain's coordinates: the joint angle plots (0 without a chain).
    pub(crate) joints: usize,
}

/// One plot: title, entities shown, constant lines drawn across it, nominal size.
struct Plot {
    name: String,
    entities: Vec<&'static str>,
    lines: Vec<f64>,
    px: (f64, f64),
}

impl Plot {
    fn new(name: String, entities: &[&'static str], px: (f64, f64)) -> Self {
        Plot {
            name,
            entities: entities.to_vec(),
            lines: Vec::new(),
            px,
        }
    }

    /// The view: contents, legend corner and y range fitted to what `plots` holds.
    fn view(self, plots: &Plots) -> Node {
        let entries: Vec<String> = self
            .entities
            .iter()
            .flat_map(|e| plots.names.get(e).cloned().unwrap_or_default())
            .collect();
        let data: Vec<&Extent> = self
            .entities
            .iter()
            .filter_map(|e| plots.extents.get(e))
            .collect();
        let f: Fit = fit(&data, &self.lines, &entries, self.px);
        let per_cable = !self
            .entities
            .iter()
            .any(|e| [ORIENTATION, ORIENTATION_ERROR, JOINTS, JOINT_ERROR].contains(e));
        let name = if f.legend_visible || entries.is_empty() || !per_cable {
            self.name
        } else if self.entities.contains(&TENSION_ESTIMATED) {
            format!(
                "{} (colours: the cable exits in the scene; dark: the drives' estimate)",
                self.name
            )
        } else {
            format!(
                "{} (colours: the cable exits in the scene; light: planned)",
                self.name
            )
        };
        Node::View(ViewSpec {
            class: "TimeSeries",
            name,
            origin: "/".into(),
            contents: self.entities.iter().map(|e| format!("+ {e}")).collect(),
            fit: Some(f),
        })
    }
}

fn container(kind: ContainerKind, name: Option<&str>, children: Vec<Node>, shares: Vec<f32>) -> Node {
    Node::Container {
        kind,
        name: name.map(String::from),
        children,
        shares,
        grid_columns: None,
    }
}

/// Whether the torque limits are drawn: when [`limit_on_scale`] for the recorded torques, or
/// before the run for the expected ones.
fn torque_limits_on_scale(notes: &Notes, plots: &Plots) -> bool {
    let (lo, hi) = plots
        .extents
        .get(TORQUE)
        .and_then(Extent::range)
        .unwrap_or(notes.torque_expected);
    notes
        .torque_limits
        .iter()
        .any(|u| limit_on_scale(*u, lo.min(0.0), hi.max(0.0)))
}

/// The layout tree of a recording (see [`crate::blueprint`]), every plot fitted to `plots`.
pub(crate) fn layout(notes: &Notes, plots: &Plots) -> Node {
    let u = &notes.unit;
    let scene = Node::View(ViewSpec {
        class: "2D",
        name: "scene (+Y up; cable colour = tension, scale at the right)".into(),
        origin: "/".into(),
        contents: vec![format!("+ {WORLD}/**")],
        fit: None,
    });
    let log = Node::View(ViewSpec {
        class: "TextLog",
        name: "log (slack events)".into(),
        origin: "/log".into(),
        contents: vec!["+ $origin/**".into()],
        fit: None,
    });
    let left = container(ContainerKind::Vertical, None, vec![scene, log], vec![4.0, 1.0]);
    let mut tension = Plot::new(
        format!("cable tensions [N]{}", notes.tension_note),
        &[TENSION, TENSION_LIMITS],
        GRID_PLOT_PX,
    );
    tension.lines.clone_from(&notes.tension_lines);
    let torque = if torque_limits_on_scale(notes, plots) {
        let mut p = Plot::new(
            "motor torques [N m]".into(),
            &[TORQUE, TORQUE_LIMITS],
            GRID_PLOT_PX,
        );
        p.lines.clone_from(&notes.torque_limits);
        p
    } else {
        let mut lim: Vec<f64> = notes.torque_limits.iter().map(|v| v.abs()).collect();
        lim.dedup();
        let lim: Vec<String> = lim.iter().map(|v| format!("+-{v} N m")).collect();
        Plot::new(
            format!("motor torques [N m] (limit {}, off scale)", lim.join(", ")),
            &[TORQUE],
            GRID_PLOT_PX,
        )
    };
    let mut plots_vs_time = vec![
        Plot::new("TCP position [m]".into(), &[POSITION], GRID_PLOT_PX),
        Plot::new("TCP velocity [m/s]".into(), &[VELOCITY], GRID_PLOT_PX),
        Plot::new(
            "tracking error, true TCP [mm]".into(),
            &[ERROR_TRUE],
            GRID_PLOT_PX,
        ),
        Plot::new(
            "tracking error, encoders [mm]".into(),
            &[ERROR_ENCODER],
            GRID_PLOT_PX,
        ),
        tension,
        torque,
    ];
    if notes.body {
        plots_vs_time.push(Plot::new(
            "orientation [rad]".into(),
            &[ORIENTATION],
            GRID_PLOT_PX,
        ));
        plots_vs_time.push(Plot::new(
            "orientation error [mrad]".into(),
            &[ORIENTATION_ERROR],
            GRID_PLOT_PX,
        ));
    }
    if notes.joints > 0 {
        // the legend of 2 f series rarely fits: the title names the coordinates' colours
        let names = ["blue", "orange", "green", "purple"];
        let key: Vec<String> = (0..notes.joints)
            .map(|k| format!("q{} {}", k + 1, names.get(k).unwrap_or(&"")))
            .collect();
        plots_vs_time.push(Plot::new(
            format!("chain coordinates [rad] ({}; light: planned)", key.join(", ")),
            &[JOINTS],
            GRID_PLOT_PX,
        ));
        plots_vs_time.push(Plot::new(
            "chain coordinate error [mrad]".into(),
            &[JOINT_ERROR],
            GRID_PLOT_PX,
        ));
    }
    let vs_time = Node::Container {
        kind: ContainerKind::Grid,
        name: Some("vs time".into()),
        children: plots_vs_time.into_iter().map(|p| p.view(plots)).collect(),
        shares: Vec::new(),
        grid_columns: Some(2),
    };
    let vs_l = container(
        ContainerKind::Vertical,
        Some("vs l (select timeline l)"),
        [
            Plot::new(
                format!("path speed [{u}/s] vs l (timeline l: 1 s = 1 {u})"),
                &[SPEED_LIMIT, SPEED_PLANNED],
                WIDE_PLOT_PX,
            ),
            Plot::new(
                format!("path acceleration [{u}/s^2] vs l (timeline l: 1 s = 1 {u})"),
                &[ACC_BOUNDS, ACC_PLANNED],
                WIDE_PLOT_PX,
            ),
            Plot::new(
                format!("tension rows: u_i <= p_i ldd <= s_i [N] at ld_lim vs l (1 s = 1 {u})"),
                &[ROWS_U, ROWS_S],
                WIDE_PLOT_PX,
            ),
        ]
        .into_iter()
        .map(|p| p.view(plots))
        .collect(),
        Vec::new(),
    );
    let plant = container(
        ContainerKind::Vertical,
        Some("plant"),
        [
            Plot::new(
                "drive and friction torque [N m]".into(),
                &[PLANT_TORQUE],
                (WIDE_PLOT_PX.0, 1.5 * WIDE_PLOT_PX.1),
            ),
            Plot::new(
                "guide wrap angle [rad]".into(),
                &[PLANT_WRAP],
                (WIDE_PLOT_PX.0, 1.5 * WIDE_PLOT_PX.1),
            ),
            Plot::new(
                "what the rig measures: tension [N], true and the drives' estimate (torque and motor encoder)".into(),
                &[RIG_TRUE, TENSION_ESTIMATED],
                (WIDE_PLOT_PX.0, 1.5 * WIDE_PLOT_PX.1),
            ),
        ]
        .into_iter()
        .map(|p| p.view(plots))
        .collect(),
        Vec::new(),
    );
    // a body's and a chain's plans have no path envelopes
    let tabs = if notes.envelopes {
        vec![vs_time, vs_l, plant]
    } else {
        vec![vs_time, plant]
    };
    let right = container(ContainerKind::Tabs, None, tabs, Vec::new());
    container(ContainerKind::Horizontal, None, vec![left, right], vec![2.0, 3.0])
}
