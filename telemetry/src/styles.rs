//! The names, colours and widths of every time series, and how a cable is named: by its number,
//! with the robot file's name where that says more than "cable N".

use crate::layout::*;
use crate::send::{names, style};
use crate::TelemetryError;
use re_sdk::RecordingStream;
use re_sdk_types::components::Color;
use taut_robot::Robot;

/// `" (NAME)"` for cable `i` (0-based) whose name in the robot file is not the default
/// `"cable {i+1}"`, else `""`: appended to "tension 1", "A1", "cable 1" where a cable is named.
pub(crate) fn cable_note(robot: &Robot, i: usize) -> String {
    let name = robot.params.cables[i].name.trim();
    if name.is_empty() || name == format!("cable {}", i + 1) {
        String::new()
    } else {
        format!(" ({name})")
    }
}

/// The labels of the cable exits: `A1`, `A2`, ... with the cable's name where it has one.
pub(crate) fn exit_labels(robot: &Robot) -> Vec<String> {
    (0..robot.cable_count())
        .map(|i| format!("A{}{}", i + 1, cable_note(robot, i)))
        .collect()
}

/// `"{prefix} {i} (NAME) {unit}"` for every cable.
fn per_cable(robot: &Robot, prefix: &str, unit: &str) -> Vec<String> {
    (0..robot.cable_count())
        .map(|i| format!("{prefix} {}{} {unit}", i + 1, cable_note(robot, i)))
        .collect()
}

/// Series names per entity: the legend entries of the plots.
pub(crate) type Names = std::collections::BTreeMap<&'static str, Vec<String>>;

/// The styles of the series panels; `tension_lines` are the tension panel's limit lines. Returns
/// the names of every entity's series.
pub(crate) fn series_styles(
    rec: &RecordingStream,
    robot: &Robot,
    tension_lines: &[(String, f64)],
) -> Result<Names, TelemetryError> {
    let m = robot.cable_count();
    let mut out = Names::new();
    let mut put = |entity: &'static str, names: Vec<String>, colors: &[Color], widths: &[f32]| {
        let r = style(rec, entity, &names, colors, widths);
        out.insert(entity, names);
        r
    };
    let planned_actual = [1.0, 2.0, 1.0, 2.0];
    put(
        POSITION,
        names(&["x planned [m]", "x actual [m]", "y planned [m]", "y actual [m]"]),
        &[LIGHT_BLUE, BLUE, LIGHT_ORANGE, ORANGE],
        &planned_actual,
    )?;
    put(
        VELOCITY,
        names(&[
            "xd planned [m/s]",
            "xd actual [m/s]",
            "yd planned [m/s]",
            "yd actual [m/s]",
        ]),
        &[LIGHT_BLUE, BLUE, LIGHT_ORANGE, ORANGE],
        &planned_actual,
    )?;
    put(
        ERROR_TRUE,
        names(&["X error, true TCP [mm]", "Y error, true TCP [mm]"]),
        &[BLUE, ORANGE],
        &[2.0, 2.0],
    )?;
    put(
        ERROR_ENCODER,
        names(&["X error, encoders [mm]", "Y error, encoders [mm]"]),
        &[BLUE, ORANGE],
        &[1.0, 1.0],
    )?;
    // actual tensions 1..m (wide), then planned 1..m (narrow, lighter)
    let actual: Vec<Color> = (0..m).map(series_color).collect();
    let planned: Vec<Color> = (0..m).map(planned_color).collect();
    let wide_narrow: Vec<f32> = [2.0, 1.0].iter().flat_map(|w| vec![*w; m]).collect();
    put(
        TENSION,
        [
            per_cable(robot, "tension", "[N]"),
            per_cable(robot, "tension", "planned [N]"),
        ]
        .concat(),
        &[actual.clone(), planned].concat(),
        &wide_narrow,
    )?;
    // what the rig measures: the true tensions 1..m (wide), the drives' estimates 1..m (the
    // cable's colour darkened, narrow)
    put(
        RIG_TRUE,
        per_cable(robot, "tension", "true [N]"),
        &actual,
        &vec![2.0; m],
    )?;
    put(
        TENSION_ESTIMATED,
        per_cable(robot, "tension", "drive estimate [N]"),
        &(0..m).map(estimated_color).collect::<Vec<_>>(),
        &vec![1.0; m],
    )?;
    put(
        TENSION_LIMITS,
        tension_lines.iter().map(|l| l.0.clone()).collect::<Vec<_>>(),
        &vec![RED; tension_lines.len()],
        &vec![1.0; tension_lines.len()],
    )?;
    put(
        TORQUE,
        per_cable(robot, "torque", "[N m]"),
        &actual,
        &vec![2.0; m],
    )?;
    let lim = torque_limit_values(&robot.params.cables);
    let lim_names: Vec<String> = if lim.len() == 2 {
        names(&["+torque limit [N m]", "-torque limit [N m]"])
    } else {
        per_cable(robot, "torque limit", "[N m]")
            .into_iter()
            .flat_map(|n| [format!("+{n}"), format!("-{n}")])
            .collect()
    };
    put(
        TORQUE_LIMITS,
        lim_names,
        &vec![RED; lim.len()],
        &vec![1.0; lim.len()],
    )?;
    put(
        PLANT_TORQUE,
        [
            per_cable(robot, "drive torque", "[N m]"),
            per_cable(robot, "friction torque", "[N m]"),
        ]
        .concat(),
        &[actual.clone(), actual.clone()].concat(),
        &[2.0, 1.0].iter().flat_map(|w| vec![*w; m]).collect::<Vec<f32>>(),
    )?;
    put(
        PLANT_WRAP,
        per_cable(robot, "guide wrap angle", "[rad]"),
        &actual,
        &vec![1.5; m],
    )?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cable_named_in_the_robot_file_carries_its_name() {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/robots/padova_2cable.toml");
        let text = std::fs::read_to_string(file).unwrap();
        let paper = Robot::from_toml_str(&text, file).unwrap();
        // the default names add nothing: the paper machine's labels and series names stay
        assert_eq!(exit_labels(&paper), ["A1", "A2"]);
        assert_eq!(
            per_cable(&paper, "tension", "[N]"),
            ["tension 1 [N]", "tension 2 [N]"]
        );
        let named = text.replacen("name = \"cable 1\"", "name = \"left\"", 1);
        assert_ne!(named, text);
        let named = Robot::from_toml_str(&named, file).unwrap();
        assert_eq!(exit_labels(&named), ["A1 (left)", "A2"]);
        assert_eq!(
            per_cable(&named, "torque", "[N m]"),
            ["torque 1 (left) [N m]", "torque 2 [N m]"]
        );
    }
}
