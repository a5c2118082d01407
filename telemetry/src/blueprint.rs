//! The viewer's layout, written from Rerun's low-level blueprint archetypes (`ViewportBlueprint`,
//! `ContainerBlueprint`, `ViewBlueprint`, `ViewContents`, `PlotLegend`, `ScalarAxis`,
//! `PanelBlueprint`, `TimePanelBlueprint`) and sent with `RecordingStream::send_blueprint`: they
//! set what the builder API cannot (a plot's legend corner, its y range).
//!
//! ```text
//! +---------------------------+----------------------------------------------+
//! | scene (2-D, +Y up)        | [vs time] [vs l] [plant]          (tabs)     |
//! |  /world/** with the       |  TCP position         | TCP velocity         |
//! |  tension colour scale     |  error, true TCP      | error, encoders      |
//! +---------------------------+  cable tensions       | motor torques        |
//! | log /log/**               |                                              |
//! +---------------------------+----------------------------------------------+
//!            40 %                                 60 %
//! ```
//! The blueprint, selection and time panels are collapsed; the time panel is on `time`,
//! following the data. Each plot's legend sits in the corner its data leaves free: the y axis is
//! the data's range, widened only as far as that corner needs to hold the legend (see [`crate::fit::fit`]);
//! a plot whose legend would fill more than [`crate::fit::LEGEND_MAX_HEIGHT`] of it hides the
//! legend and its title says the colours are those of the cable exits in the scene.
//!
//! The blueprint is sent twice into one blueprint store: when the recorder opens (the layout,
//! y axes automatic) and when the run ends (the same views, each plot fitted to what was
//! recorded); the viewer shows the last.

use crate::fit::Fit;
use crate::TelemetryError;
use re_sdk::external::re_log_types::{ApplicationId, BlueprintActivationCommand, RecordingId};
use re_sdk::log::LogMsg;
use re_sdk::{RecordingStream, RecordingStreamBuilder};
use re_sdk_types::blueprint::archetypes::{
    ContainerBlueprint, PanelBlueprint, PlotLegend, ScalarAxis, TimePanelBlueprint, ViewBlueprint,
    ViewContents, ViewportBlueprint,
};
use re_sdk_types::blueprint::components::{
    ActiveTab, AutoLayout, AutoViews, ColumnShare, ContainerKind, GridColumns, IncludedContent,
    LockRangeDuringZoom, PanelState, PlayState, QueryExpression, RootContainer, RowShare, TimelineName,
    ViewClass,
};
use re_sdk_types::components::{Name, Range1D, Visible};
use re_sdk_types::datatypes::{Bool, Float32, UInt32};

/// One view of the layout.
#[derive(Debug, Clone)]
pub struct ViewSpec {
    /// `TimeSeries`, `2D` or `TextLog`.
    pub class: &'static str,
    pub name: String,
    pub origin: String,
    /// Query expressions (`+ PATH/**`, `- PATH`), as the viewer takes them.
    pub contents: Vec<String>,
    /// The plot's legend and y range (time series only).
    pub fit: Option<Fit>,
}

/// A node of the layout: a container of nodes or a view.
#[derive(Debug, Clone)]
pub enum Node {
    Container {
        kind: ContainerKind,
        name: Option<String>,
        children: Vec<Node>,
        /// Column shares (horizontal) or row shares (vertical).
        shares: Vec<f32>,
        grid_columns: Option<u32>,
    },
    View(ViewSpec),
}

/// A UUID (version 4 form) numbered `k`, as bytes and as text: the same ids in every blueprint
/// of a run, so that the second one updates the first.
fn uuid(k: usize) -> ([u8; 16], String) {
    let mut b = [0u8; 16];
    b[..4].copy_from_slice(&[0x7a, 0x07, 0x5e, 0x00]);
    b[6] = 0x40;
    b[8] = 0x80;
    b[10..].copy_from_slice(&(k as u64).to_be_bytes()[2..]);
    let h: String = b.iter().map(|v| format!("{v:02x}")).collect();
    let text = format!(
        "{}-{}-{}-{}-{}",
        &h[..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..]
    );
    (b, text)
}

/// Log `node` (numbered from `next`) into the blueprint stream; its entity path.
fn log_node(bp: &RecordingStream, node: &Node, next: &mut usize) -> Result<String, TelemetryError> {
    let err = |e: re_sdk::RecordingStreamError| TelemetryError::log("blueprint", e);
    *next += 1;
    let id = uuid(*next).1;
    match node {
        Node::View(v) => {
            let path = format!("view/{id}");
            let contents = ViewContents::new(v.contents.iter().map(|q| QueryExpression(q.clone().into())));
            bp.log(format!("{path}/ViewContents"), &contents).map_err(err)?;
            let arch = ViewBlueprint::new(ViewClass(v.class.into()))
                .with_display_name(Name(v.name.clone().into()))
                .with_space_origin(v.origin.as_str());
            bp.log(path.as_str(), &arch).map_err(err)?;
            if let Some(f) = v.fit {
                let legend = PlotLegend::new()
                    .with_corner(f.corner.component())
                    .with_visible(Visible(Bool(f.legend_visible)));
                bp.log(format!("{path}/PlotLegend"), &legend).map_err(err)?;
                if let Some(r) = f.range {
                    let axis = ScalarAxis::new()
                        .with_range(Range1D(r.into()))
                        .with_zoom_lock(LockRangeDuringZoom(Bool(false)));
                    bp.log(format!("{path}/ScalarAxis"), &axis).map_err(err)?;
                }
            }
            Ok(path)
        }
        Node::Container {
            kind,
            name,
            children,
            shares,
            grid_columns,
        } => {
            let path = format!("container/{id}");
            let mut kids = Vec::new();
            for c in children {
                kids.push(log_node(bp, c, next)?);
            }
            let mut arch = ContainerBlueprint::new(*kind)
                .with_contents(kids.iter().map(|k| IncludedContent(k.as_str().into())));
            if let Some(n) = name {
                arch = arch.with_display_name(Name(n.clone().into()));
            }
            if !shares.is_empty() {
                let f = shares.iter().map(|s| Float32(*s));
                arch = match kind {
                    ContainerKind::Horizontal => arch.with_col_shares(f.map(ColumnShare)),
                    _ => arch.with_row_shares(f.map(RowShare)),
                };
            }
            if let Some(g) = grid_columns {
                arch = arch.with_grid_columns(GridColumns(UInt32(*g)));
            }
            if *kind == ContainerKind::Tabs {
                if let Some(first) = kids.first() {
                    arch = arch.with_active_tab(ActiveTab(first.as_str().into()));
                }
            }
            bp.log(path.as_str(), &arch).map_err(err)?;
            Ok(path)
        }
    }
}

/// The blueprint messages of `root`: viewport, containers, views and collapsed panels, in the
/// blueprint store `store` of application `app`, at blueprint step `step`.
fn messages(app: ApplicationId, store: &str, root: &Node, step: i64) -> Result<Vec<LogMsg>, TelemetryError> {
    let err = |e: re_sdk::RecordingStreamError| TelemetryError::log("blueprint", e);
    let (bp, storage) = RecordingStreamBuilder::new(app)
        .recording_id(RecordingId::from(store))
        .blueprint()
        .memory()
        .map_err(err)?;
    bp.set_time_sequence("blueprint", step);
    let mut next = 0;
    log_node(&bp, root, &mut next)?;
    // the root is the first node numbered
    bp.log(
        "viewport",
        &ViewportBlueprint::new()
            .with_root_container(RootContainer(re_sdk_types::datatypes::Uuid::from(uuid(1).0)))
            .with_auto_layout(AutoLayout(Bool(false)))
            .with_auto_views(AutoViews(Bool(false))),
    )
    .map_err(err)?;
    for panel in ["blueprint_panel", "selection_panel"] {
        bp.log(panel, &PanelBlueprint::new().with_state(PanelState::Collapsed))
            .map_err(err)?;
    }
    bp.log(
        "time_panel",
        &TimePanelBlueprint::new()
            .with_state(PanelState::Collapsed)
            .with_timeline(TimelineName(crate::layout::TIME.into()))
            .with_play_state(PlayState::Following),
    )
    .map_err(err)?;
    Ok(storage.take())
}

/// Send the blueprint of `root` through `rec` (into the blueprint store `store`, at step `step`)
/// and make it the active and default one of the application.
pub(crate) fn send(rec: &RecordingStream, store: &str, root: &Node, step: i64) -> Result<(), TelemetryError> {
    let app = rec
        .store_info()
        .map(|i| i.application_id().clone())
        .unwrap_or_else(|| ApplicationId::from("taut"));
    let msgs = messages(app, store, root, step)?;
    let Some(id) = msgs.iter().find_map(|m| match m {
        LogMsg::SetStoreInfo(info) => Some(info.info.store_id.clone()),
        _ => None,
    }) else {
        return Err(TelemetryError::log("blueprint", "no store info in the blueprint"));
    };
    rec.send_blueprint(
        msgs,
        BlueprintActivationCommand {
            blueprint_id: id,
            make_active: true,
            make_default: true,
        },
    );
    Ok(())
}
