//! `--live` as the Foxglove app meets it: a WebSocket client speaking
//! Foxglove's protocol (subprotocol `foxglove.sdk.v1`) connects to the server
//! `m16ib lift --live` starts, reads the server info and the channel
//! advertisements, subscribes to `/joint_states` and decodes the first message
//! with the protobuf schema advertised for it; and the addresses refused.

use crate::support::{m16ib, s};
use std::process::Command;

#[cfg(feature = "live")]
#[test]
fn a_viewer_receives_the_server_info_the_channels_and_the_first_sample() {
    use std::collections::BTreeMap;
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;

    use base64::Engine as _;
    use prost_reflect::{DescriptorPool, DynamicMessage};
    use serde_json::Value;
    use tungstenite::client::IntoClientRequest;
    use tungstenite::Message;

    let dir = scratch!("viewer");
    let out = dir.join("out");
    // Port 0: the server takes a free port and prints it.
    let mut child = Command::new(env!("CARGO_BIN_EXE_m16ib"))
        .args(["lift", "--no-plots", "--out", s(&out), "--live", "127.0.0.1:0", "--once", "--speed", "20"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let url = loop {
        let line = lines.next().expect("m16ib ended before serving").unwrap();
        if let Some(url) = line.strip_prefix("Open connection → Foxglove WebSocket → ") {
            break url.to_string();
        }
    };
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");
    // The log is written as usual, before the server plays.
    assert!(out.join("lift.mcap").is_file() && out.join("lift.csv").is_file());

    let mut request = url.as_str().into_client_request().unwrap();
    request.headers_mut().insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
    let (mut ws, response) = tungstenite::connect(request).expect("connect");
    assert_eq!(response.headers()["sec-websocket-protocol"], "foxglove.sdk.v1");

    // The server info, then the advertisements of every channel of the log.
    let mut info = None;
    let mut channels: BTreeMap<String, Value> = BTreeMap::new();
    while info.is_none() || !channels.contains_key("/joint_states") || channels.len() < 7 {
        let Message::Text(text) = ws.read().unwrap() else { continue };
        let v: Value = serde_json::from_str(text.as_str()).unwrap();
        match v["op"].as_str() {
            Some("serverInfo") => info = Some(v),
            Some("advertise") => {
                for c in v["channels"].as_array().unwrap() {
                    channels.insert(c["topic"].as_str().unwrap().to_string(), c.clone());
                }
            }
            _ => {}
        }
    }
    assert!(info.unwrap()["name"].as_str().unwrap().starts_with("m16ib"));
    let topics: Vec<&str> = channels.keys().map(String::as_str).collect();
    for t in ["/joint_states", "/tf", "/scene", "/path", "/end_effector/pose", "/end_effector/state", "/joint_wrenches"]
    {
        assert!(topics.contains(&t), "{t} not advertised: {topics:?}");
    }
    let joints = &channels["/joint_states"];
    assert_eq!(joints["schemaName"], "foxglove.JointStates");
    assert_eq!(joints["encoding"], "protobuf");
    assert_eq!(channels["/joint_wrenches"]["encoding"], "json");

    let subscribe = serde_json::json!({
        "op": "subscribe",
        "subscriptions": [{ "id": 7, "channelId": joints["id"] }]
    });
    ws.send(Message::Text(subscribe.to_string().into())).unwrap();
    // A message data frame: opcode 1, subscription id (u32 LE), log time (u64 LE), payload.
    let payload = loop {
        if let Message::Binary(b) = ws.read().unwrap() {
            if b[0] == 1 && u32::from_le_bytes(b[1..5].try_into().unwrap()) == 7 {
                break b[13..].to_vec();
            }
        }
    };
    let descriptors = base64::engine::general_purpose::STANDARD.decode(joints["schema"].as_str().unwrap()).unwrap();
    let pool = DescriptorPool::decode(&descriptors[..]).unwrap();
    let msg = DynamicMessage::decode(pool.get_message_by_name("foxglove.JointStates").unwrap(), &payload[..]).unwrap();
    let list = msg.get_field_by_name("joints").unwrap();
    let list = list.as_list().unwrap();
    assert_eq!(list.len(), 6);
    // The first sample of the trajectory, as lift.csv has it (t, q1 … q6, qd1 …, qdd1 …, tau1 …).
    let csv = std::fs::read_to_string(out.join("lift.csv")).unwrap();
    let row: Vec<f64> = csv.lines().nth(1).unwrap().split(',').map(|f| f.parse().unwrap()).collect();
    assert_eq!(row[0], 0.0);
    for (i, j) in list.iter().enumerate() {
        let j = j.as_message().unwrap();
        let field = |name: &str| j.get_field_by_name(name).unwrap().as_f64().unwrap();
        assert_eq!(j.get_field_by_name("name").unwrap().as_str().unwrap(), format!("joint_{}", i + 1));
        assert_eq!(field("position"), row[1 + i], "joint {}", i + 1);
        assert_eq!(field("velocity"), row[7 + i], "joint {}", i + 1);
        assert_eq!(field("acceleration"), row[13 + i], "joint {}", i + 1);
        assert_eq!(field("effort"), row[19 + i], "joint {}", i + 1);
    }
    // --once: m16ib ends after the playback (10 s at 20×).
    let rest: Vec<String> = lines.map(Result::unwrap).collect();
    assert!(rest.iter().any(|l| l.starts_with("live: played")), "{rest:?}");
    assert!(child.wait().unwrap().success());
}

/// A refused run: exit 2, the message names `flag`, and nothing is written.
fn refused(args: &[&str], flag: &str) {
    let dir = scratch!(&format!("refused-{}", args.len()));
    let out = dir.join("out");
    let mut all = vec!["lift", "--out", s(&out)];
    all.extend_from_slice(args);
    let o = m16ib(&all);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(flag), "{args:?}: {stderr}");
    assert!(!out.exists(), "{args:?} wrote {out:?}");
}

#[test]
fn unusable_addresses_and_speeds_are_refused_before_anything_is_written() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let busy = taken.local_addr().unwrap().to_string();
    refused(&["--live", &busy], "--live");
    refused(&["--live", "nowhere"], "--live");
    refused(&["--live", "127.0.0.1:99999"], "--live");
    // An address of another machine cannot be listened on.
    refused(&["--live", "192.0.2.1:8765"], "--live");
    // (Without the live view built in, every --live is refused naming --live.)
    let speed = if cfg!(feature = "live") { "--speed" } else { "--live" };
    refused(&["--live", "127.0.0.1:0", "--speed", "0"], speed);
    refused(&["--live", "127.0.0.1:0", "--speed", "inf"], speed);
    // --speed and --once mean nothing without --live.
    refused(&["--once"], "--live");
    drop(taken);
}
