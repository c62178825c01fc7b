//! `lift.layout.json`: a Foxglove layout for `lift.mcap`.
//!
//! Foxglove's layout file is the JSON it exports from the Layouts menu:
//! `configById` maps panel ids (`Type!suffix`) to each panel's settings,
//! `layout` arranges them as a binary tree of splits (`first`, `second`,
//! `direction`, `splitPercentage`). This one has a 3D panel following the
//! robot's base link with `/scene`, `/path` and `/end_effector/pose` shown, beside three
//! plots against time: joint positions, joint velocities and motor torques.
//! Import it in Foxglove with Layouts → "Import from file…".

use serde_json::{json, Value};

use m16ib_core::Robot;

use crate::mcap::topics;

/// One Plot panel: `field` of every joint in `/joint_states`, labelled with the robot's joint names.
fn joint_plot(robot: &Robot, title: &str, field: &str) -> Value {
    let paths: Vec<Value> = (robot.names().joints.iter().enumerate())
        .map(|(i, name)| {
            json!({
                "value": format!("{}.joints[{i}].{field}", topics::JOINT_STATES),
                "enabled": true,
                "timestampMethod": "receiveTime",
                "label": name
            })
        })
        .collect();
    json!({
        "foxglovePanelTitle": title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": false,
        "isSynced": true,
        "xAxisVal": "timestamp",
        "sidebarDimension": 240
    })
}

/// The layout of a log of `robot` as a JSON value.
pub fn layout(robot: &Robot) -> Value {
    layout_of(robot, false)
}

/// The layout of a simulation's log ([`crate::mcap::mcap_bytes_with_plan`]):
/// [`layout`] with the plan's ghost (`/plan/scene`) shown too.
pub fn layout_with_plan(robot: &Robot) -> Value {
    layout_of(robot, true)
}

fn layout_of(robot: &Robot, plan: bool) -> Value {
    let mut v = json!({
        "configById": {
            "3D!m16ib": {
                "foxglovePanelTitle": m16ib_core::model::presets::title(robot),
                "followTf": robot.names().base,
                "followMode": "follow-pose",
                "cameraState": {
                    "perspective": true,
                    "distance": 3.5,
                    "phi": 65.0,
                    "thetaOffset": 135.0,
                    "target": [0.0, 0.0, 0.0],
                    "targetOffset": [0.0, 0.3, 0.6],
                    "targetOrientation": [0.0, 0.0, 0.0, 1.0],
                    "fovy": 45.0,
                    "near": 0.01,
                    "far": 100.0
                },
                "scene": { "enableStats": false },
                "transforms": { "showLabel": true, "axisScale": 0.6 },
                "topics": {
                    (topics::SCENE): { "visible": true },
                    (topics::PATH): { "visible": true },
                    (topics::END_EFFECTOR_POSE): { "visible": true }
                },
                "layers": {
                    "grid": {
                        "visible": true,
                        "frameLocked": true,
                        "label": "Grid",
                        "instanceId": "grid",
                        "layerId": "foxglove.Grid",
                        "size": 4,
                        "divisions": 40,
                        "lineWidth": 1,
                        "color": "#248eff",
                        "position": [0, 0, 0],
                        "rotation": [0, 0, 0],
                        "order": 1
                    }
                }
            },
            "Plot!positions": joint_plot(robot, "Joint positions (rad)", "position"),
            "Plot!velocities": joint_plot(robot, "Joint velocities (rad/s)", "velocity"),
            "Plot!torques": joint_plot(robot, "Motor torques (N·m)", "effort")
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": {
            "direction": "row",
            "splitPercentage": 55,
            "first": "3D!m16ib",
            "second": {
                "direction": "column",
                "splitPercentage": 33,
                "first": "Plot!positions",
                "second": {
                    "direction": "column",
                    "splitPercentage": 50,
                    "first": "Plot!velocities",
                    "second": "Plot!torques"
                }
            }
        }
    });
    if plan {
        v["configById"]["3D!m16ib"]["topics"][topics::PLAN_SCENE] = json!({ "visible": true });
    }
    v
}

/// The layout file's text for a log of `robot`.
pub fn layout_json(robot: &Robot) -> String {
    format!("{:#}\n", layout(robot))
}

/// The layout file's text for a simulation's log of `robot` ([`layout_with_plan`]).
pub fn layout_json_with_plan(robot: &Robot) -> String {
    format!("{:#}\n", layout_with_plan(robot))
}
