//! A payload on a passive chain in the recording: the links drawn joint to joint and the joints
//! marked at each scene row (forward kinematics of the tick's true coordinates), the chain's
//! base joint, the static content of a chain's recording (no workspace map or envelopes: those
//! are a point payload's) and the styles of its coordinate series. The payload itself is drawn as
//! a point's or, when it is a body, as a body's ([`crate::body`]).

use crate::layout::*;
use crate::send::{p2, put, send_cols, style};
use crate::styles::Names;
use crate::TelemetryError;
use nalgebra::{DVector, Vector2};
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips2D, Points2D};
use taut_planner::chain_plan::ChainPlan;
use taut_robot::chain::Chain;
use taut_robot::Robot;

/// Samples of the planned path drawn in the scene.
const PATH_SAMPLES: usize = 400;

/// The chain's scene rows.
#[derive(Default)]
pub(crate) struct ChainColumns {
    /// Per row: the joints from the base joint to the chain's end (one strip).
    links: Vec<Vec<[f32; 2]>>,
}

impl ChainColumns {
    /// The row of the coordinates `q` of `chain`.
    pub(crate) fn push(&mut self, chain: &Chain, q: &[f64]) {
        let pose = chain.fk(&DVector::from_column_slice(q));
        self.links
            .push(pose.joints.iter().map(|j| p2(j.x, j.y)).collect());
    }

    /// Send the rows against `time` (one per row).
    pub(crate) fn send(
        self,
        rec: &RecordingStream,
        time: impl Fn() -> TimeColumn,
    ) -> Result<(), TelemetryError> {
        if self.links.is_empty() {
            return Ok(());
        }
        let lengths: Vec<usize> = self.links.iter().map(Vec::len).collect();
        send_cols(
            rec,
            CHAIN_JOINTS,
            time(),
            Points2D::update_fields()
                .with_positions(self.links.iter().flatten().copied())
                .columns(lengths)
                .map(Iterator::collect),
        )?;
        send_cols(
            rec,
            CHAIN_LINKS,
            time(),
            LineStrips2D::update_fields()
                .with_strips(self.links)
                .columns_of_unit_batches()
                .map(Iterator::collect),
        )
    }
}

/// The static content of a chain's recording: the machine, the chain's base joint, the planned
/// path of the payload (the body origin) and its ends, the styles of the links, the joints and
/// the payload (a body's outline, axis and attachments where it is one).
pub(crate) fn statics(
    rec: &RecordingStream,
    robot: &Robot,
    chain: &Chain,
    plan: &ChainPlan,
) -> Result<(), TelemetryError> {
    let v = &plan.verification;
    crate::statics::machine(rec, robot, (v.bound_min_n, v.bound_max_n))?;
    let len = plan.path.length();
    let points: Vec<Vector2<f64>> = (0..=PATH_SAMPLES)
        .map(|k| plan.path.at(len * k as f64 / PATH_SAMPLES as f64).q.xy())
        .collect();
    crate::statics::path_line(rec, &points, (points[0], points[PATH_SAMPLES]))?;
    let o = chain.base_joint();
    put(
        rec,
        CHAIN_BASE,
        &Points2D::new([p2(o.x, o.y)])
            .with_labels(["O"])
            .with_colors([ARM_COLOR])
            .with_radii([0.015f32])
            .with_draw_order(6.0),
    )?;
    put(
        rec,
        CHAIN_LINKS,
        &LineStrips2D::update_fields()
            .with_colors([ARM_COLOR])
            .with_radii([0.008f32])
            .with_draw_order(2.0),
    )?;
    put(
        rec,
        CHAIN_JOINTS,
        &Points2D::update_fields()
            .with_colors([GREY])
            .with_radii([0.011f32])
            .with_draw_order(2.5),
    )?;
    if chain.params.payload.body().is_some() {
        crate::body::styles(rec, robot.cable_count())?;
        crate::statics::payload_styles(rec, 0.006)
    } else {
        crate::statics::payload_styles(rec, robot.params.payload.disk_radius_m)
    }
}

/// The names of the chain's coordinates: `q1`.. `qn` the links' angles, then a pivoted body's
/// orientation.
fn coordinate_names(chain: &Chain) -> Vec<String> {
    let n = chain.link_count();
    (0..chain.freedom())
        .map(|k| {
            if k < n {
                format!("q{} link {}", k + 1, k + 1)
            } else {
                format!("q{} body", k + 1)
            }
        })
        .collect()
}

/// The styles of the coordinate series (planned light and narrow, actual wide, in coordinate
/// `k`'s colour), added to `names`.
pub(crate) fn series_styles(
    rec: &RecordingStream,
    chain: &Chain,
    names_out: &mut Names,
) -> Result<(), TelemetryError> {
    let q = coordinate_names(chain);
    let f = q.len();
    let names: Vec<String> = q
        .iter()
        .flat_map(|n| [format!("{n} planned [rad]"), format!("{n} actual [rad]")])
        .collect();
    let colors: Vec<_> = (0..f).flat_map(|k| [planned_color(k), series_color(k)]).collect();
    let widths: Vec<f32> = (0..f).flat_map(|_| [1.0, 2.0]).collect();
    style(rec, JOINTS, &names, &colors, &widths)?;
    names_out.insert(JOINTS, names);
    let names: Vec<String> = q
        .iter()
        .map(|n| format!("{n} error, planned - actual [mrad]"))
        .collect();
    let colors: Vec<_> = (0..f).map(series_color).collect();
    style(rec, JOINT_ERROR, &names, &colors, &vec![2.0; f])?;
    names_out.insert(JOINT_ERROR, names);
    Ok(())
}
