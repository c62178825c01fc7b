"""ROS 2 bags in and out, against the pure-Python rosbag2 library rosbags and the MCAP
project's ROS 2 decoder (mcap-ros2-support), both test-only: bags rosbags writes (MoveIt's
JointTrajectory and DisplayTrajectory, a recorded JointState stream) read to the same
numbers, m16ib's bags read back by both to the same numbers, names and stamps, and bad bags
refused by topic, message and field."""

import numpy as np
import pytest

import m16ib
from conftest import run_cli

rosbags = pytest.importorskip("rosbags", reason="rosbags (pip install rosbags) is not installed")
from rosbags.rosbag2 import Reader, StoragePlugin, Writer  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

JOINTS = [f"joint_{i}" for i in range(1, 7)]

# moveit_msgs' definitions (the fields, as MoveIt 2 defines them) for rosbags' typestore.
MOVEIT = {
    "moveit_msgs/msg/DisplayTrajectory": "string model_id\nmoveit_msgs/RobotTrajectory[] trajectory\n"
    "moveit_msgs/RobotState trajectory_start",
    "moveit_msgs/msg/RobotTrajectory": "trajectory_msgs/JointTrajectory joint_trajectory\n"
    "trajectory_msgs/MultiDOFJointTrajectory multi_dof_joint_trajectory",
    "moveit_msgs/msg/RobotState": "sensor_msgs/JointState joint_state\nsensor_msgs/MultiDOFJointState multi_dof_joint_state\n"
    "moveit_msgs/AttachedCollisionObject[] attached_collision_objects\nbool is_diff",
    "moveit_msgs/msg/AttachedCollisionObject": "string link_name\nmoveit_msgs/CollisionObject object\n"
    "string[] touch_links\ntrajectory_msgs/JointTrajectory detach_posture\nfloat64 weight",
    "moveit_msgs/msg/CollisionObject": "std_msgs/Header header\ngeometry_msgs/Pose pose\nstring id\n"
    "object_recognition_msgs/ObjectType type\nshape_msgs/SolidPrimitive[] primitives\ngeometry_msgs/Pose[] primitive_poses\n"
    "shape_msgs/Mesh[] meshes\ngeometry_msgs/Pose[] mesh_poses\nshape_msgs/Plane[] planes\ngeometry_msgs/Pose[] plane_poses\n"
    "string[] subframe_names\ngeometry_msgs/Pose[] subframe_poses\nbyte ADD=0\nbyte REMOVE=1\nbyte operation",
    "object_recognition_msgs/msg/ObjectType": "string key\nstring db",
}


@pytest.fixture(scope="module")
def ts():
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = {}
    for name, text in MOVEIT.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def write_bag(path, ts, topics):
    """A rosbag2 bag folder (MCAP storage) of topics: [(topic, msgtype, [(ns, message), …]), …]."""
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        for topic, msgtype, messages in topics:
            c = w.add_connection(topic, msgtype, typestore=ts)
            for ns, msg in messages:
                w.write(c, ns, ts.serialize_cdr(msg, msgtype))
    return path


def duration(ts, seconds):
    ns = int(round(seconds * 1e9))
    return ts.types["builtin_interfaces/msg/Duration"](sec=ns // 10**9, nanosec=ns % 10**9)


def stamp(ts, seconds):
    ns = int(round(seconds * 1e9))
    return ts.types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)


def header(ts, seconds=0.0):
    return ts.types["std_msgs/msg/Header"](stamp=stamp(ts, seconds), frame_id="")


def joint_trajectory(ts, traj, names=JOINTS, order=None, extra=None):
    """traj as a JointTrajectory with its joints in `order` (plus an `extra` joint of zeros)."""
    jt = ts.types["trajectory_msgs/msg/JointTrajectory"]
    pt = ts.types["trajectory_msgs/msg/JointTrajectoryPoint"]
    order = list(range(6)) if order is None else order
    cols = lambda a: np.concatenate([a[:, order], np.zeros((len(a), 1))], axis=1) if extra else a[:, order]  # noqa: E731
    q, qd, qdd = (np.ascontiguousarray(cols(a)) for a in (traj.q, traj.qd, traj.qdd))
    points = [pt(positions=q[k], velocities=qd[k], accelerations=qdd[k], effort=np.array([], dtype=float),
                 time_from_start=duration(ts, traj.t[k])) for k in range(len(traj))]
    joint_names = [names[i] for i in order] + ([extra] if extra else [])
    return jt(header=header(ts), joint_names=joint_names, points=points)


@pytest.fixture(scope="module")
def plan():
    return m16ib.lift(dt=0.04)


def test_a_moveit_joint_trajectory_reads_to_the_same_numbers_and_torques(tmp_path, ts, plan):
    order = [3, 0, 5, 1, 4, 2]
    msg = joint_trajectory(ts, plan, order=order, extra="gripper_finger")
    bag = write_bag(tmp_path / "plan", ts, [("/planned", "trajectory_msgs/msg/JointTrajectory", [(10**9, msg)])])
    back = m16ib.read_bag(bag)
    np.testing.assert_array_equal(back.q, plan.q)
    np.testing.assert_array_equal(back.qd, plan.qd)
    np.testing.assert_array_equal(back.qdd, plan.qdd)
    np.testing.assert_allclose(back.t, plan.t, rtol=0, atol=1e-9)
    assert back.tau is None and back.tau_measured is None
    # The torques equal those of the same motion read from its CSV.
    csv = tmp_path / "plan.csv"
    plan.write_csv(csv)
    from_bag = m16ib.dynamics(back, rates="file")
    from_csv = m16ib.dynamics(csv, rates="file")
    np.testing.assert_allclose(from_bag.tau, from_csv.tau, rtol=1e-12, atol=1e-9)
    # The CLI: the gripper joint named and ignored, the torques in its CSV the same.
    out = tmp_path / "out"
    run = run_cli("dynamics", "--bag", bag, "--out", out, "--no-plots", "--no-mcap")
    assert "gripper_finger" in run.stderr and "file rates" in run.stdout
    cli = np.loadtxt(out / "plan.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(cli[:, 19:25], from_csv.tau, rtol=1e-12, atol=1e-9)


def test_a_display_trajectory_gives_each_plan_by_index(tmp_path, ts, plan):
    rt = ts.types["moveit_msgs/msg/RobotTrajectory"]
    mdof = ts.types["trajectory_msgs/msg/MultiDOFJointTrajectory"](header=header(ts), joint_names=[], points=[])
    js = ts.types["sensor_msgs/msg/JointState"](header=header(ts), name=JOINTS, position=plan.q[0],
                                                velocity=np.array([], dtype=float), effort=np.array([], dtype=float))
    mjs = ts.types["sensor_msgs/msg/MultiDOFJointState"](header=header(ts), joint_names=[], transforms=[], twist=[], wrench=[])
    start = ts.types["moveit_msgs/msg/RobotState"](joint_state=js, multi_dof_joint_state=mjs, attached_collision_objects=[],
                                                   is_diff=False)
    half = m16ib.lift(dt=0.08, height=0.1)
    display = ts.types["moveit_msgs/msg/DisplayTrajectory"]
    first = display(model_id="m16ib", trajectory=[rt(joint_trajectory=joint_trajectory(ts, plan), multi_dof_joint_trajectory=mdof)],
                    trajectory_start=start)
    second = display(model_id="m16ib", trajectory=[rt(joint_trajectory=joint_trajectory(ts, half), multi_dof_joint_trajectory=mdof)] * 2,
                     trajectory_start=start)
    bag = write_bag(tmp_path / "display", ts, [("/display_planned_path", "moveit_msgs/msg/DisplayTrajectory",
                                                [(1, first), (2, second)])])
    np.testing.assert_array_equal(m16ib.read_bag(bag, index=0).q, plan.q)
    np.testing.assert_array_equal(m16ib.read_bag(bag).q, half.q)   # the last of three
    with pytest.raises(ValueError, match=r"holds 3 plan\(s\); --index 3"):
        m16ib.read_bag(bag, index=3)


def test_a_recorded_joint_state_stream_keeps_its_uneven_stamps_and_effort(tmp_path, ts):
    # A quadratic motion, stamped unevenly; the effort is what the arm would measure.
    rng = np.random.default_rng(5)
    ns = np.round((100 + np.cumsum(np.r_[0.0, rng.uniform(0.006, 0.014, 299)])) * 1e9).astype(np.int64)
    t = (ns - ns[0]) * 1e-9  # the times the stamps hold
    a, b, c = np.array([0.1, -0.3, 0.2, 0.5, -0.4, 0.3]), np.array([0.2, 0.1, -0.1, 0.4, 0.3, -0.5]), np.array([0.3, -0.2, 0.25, 0.1, 0.2, -0.3])
    q, qd, qdd = a + np.outer(t, b) + np.outer(t * t, c), b + 2 * np.outer(t, c), np.tile(2 * c, (300, 1))
    robot = m16ib.Robot.m16ib(payload=2.0)
    measured = robot.rnea(q, qd, qdd) + 1.5
    js = ts.types["sensor_msgs/msg/JointState"]
    order = [5, 2, 0, 4, 1, 3]
    msgs = [(int(ns[k]), js(header=ts.types["std_msgs/msg/Header"](stamp=ts.types["builtin_interfaces/msg/Time"](
                sec=int(ns[k] // 10**9), nanosec=int(ns[k] % 10**9)), frame_id=""), name=[JOINTS[i] for i in order] + ["rail"],
             position=np.ascontiguousarray(np.r_[q[k, order], 0.0]), velocity=np.array([], dtype=float),
             effort=np.ascontiguousarray(np.r_[measured[k, order], 0.0])))
            for k in range(len(t))]
    bag = write_bag(tmp_path / "recorded", ts, [("/joint_states", "sensor_msgs/msg/JointState", msgs)])
    back = m16ib.read_bag(bag)
    np.testing.assert_array_equal(back.t, t)
    np.testing.assert_array_equal(back.q, q)
    np.testing.assert_array_equal(back.tau_measured, measured)
    # The uneven-grid rates are exact on a quadratic motion: the torques are rnea's.
    dyn = m16ib.dynamics(back)
    np.testing.assert_allclose(dyn.qd, qd, rtol=0, atol=1e-10)
    np.testing.assert_allclose(dyn.qdd, qdd, rtol=0, atol=1e-8)
    np.testing.assert_allclose(dyn.tau, robot.rnea(q, qd, qdd), rtol=1e-9, atol=1e-7)
    # The CLI adds the measured torque and the residual (+1.5 N·m on each joint).
    out = tmp_path / "out"
    run_cli("dynamics", "--bag", bag, "--out", out, "--no-mcap")
    head = (out / "recorded.csv").read_text().splitlines()[0].split(",")
    assert head[25:31] == [f"tau_measured{i}" for i in range(1, 7)] and head[31:] == [f"tau_residual{i}" for i in range(1, 7)]
    cli = np.loadtxt(out / "recorded.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(cli[:, 31:], 1.5, atol=1e-7)
    import json
    s = json.loads((out / "recorded.summary.json").read_text())
    assert [j["mean_residual_nm"] for j in s["measured_torque"]["joints"]] == pytest.approx([1.5] * 6, abs=1e-7)
    assert (out / "plots" / "fig17_measured_torques.png").is_file()
    # Resampled: uniform, the spline through the samples.
    even = m16ib.read_bag(bag, resample=0.01)
    assert np.allclose(np.diff(even.t), 0.01)
    exact = a + np.outer(even.t, b) + np.outer(even.t**2, c)
    # The natural ends (q'' = 0 there) err by O(h²) near them; inside, a quadratic's spline is near exact.
    np.testing.assert_allclose(even.q, exact, atol=1e-5)
    np.testing.assert_allclose(even.q[50:-50], exact[50:-50], atol=1e-9)


def read_with_rosbags(path, ts):
    out = {}
    with Reader(path) as r:
        for c, t, raw in r.messages():
            out.setdefault(c.topic, []).append((t, ts.deserialize_cdr(raw, c.msgtype)))
        types = {c.topic: c.msgtype for c in r.connections}
    return out, types


def test_m16ibs_bag_reads_back_in_rosbags_and_mcap_ros2(tmp_path, ts, plan):
    path = tmp_path / "lift.ros2.mcap"
    plan.write_ros2(path)
    msgs, types = read_with_rosbags(path, ts)
    assert types == {"/robot_description": "std_msgs/msg/String", "/joint_trajectory": "trajectory_msgs/msg/JointTrajectory",
                     "/joint_states": "sensor_msgs/msg/JointState"}
    assert msgs["/robot_description"][0][1].data.startswith("<?xml")
    (t0, jt), = msgs["/joint_trajectory"]
    assert jt.joint_names == JOINTS and len(jt.points) == len(plan)
    np.testing.assert_array_equal(np.array([p.positions for p in jt.points]), plan.q)
    np.testing.assert_array_equal(np.array([p.effort for p in jt.points]), plan.tau)
    ns = np.array([p.time_from_start.sec * 10**9 + p.time_from_start.nanosec for p in jt.points])
    np.testing.assert_array_equal(ns, np.round(plan.t * 1e9).astype(np.int64))
    states = msgs["/joint_states"]
    assert [s.name for _, s in states] == [JOINTS] * len(plan)
    np.testing.assert_array_equal(np.array([s.velocity for _, s in states]), plan.qd)
    np.testing.assert_array_equal(np.array([t for t, _ in states]), ns)
    np.testing.assert_array_equal(np.array([s.header.stamp.sec * 10**9 + s.header.stamp.nanosec for _, s in states]), ns)
    # The MCAP project's decoder reads every message.
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    count = {}
    with open(path, "rb") as f:
        for _, channel, _, decoded in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages():
            count[channel.topic] = count.get(channel.topic, 0) + 1
            if channel.topic == "/joint_states":
                last = decoded
    assert count == {"/robot_description": 1, "/joint_trajectory": 1, "/joint_states": len(plan)}
    np.testing.assert_array_equal(last.position, plan.q[-1])
    # The CLI's --ros2 writes the same bytes, and m16ib reads its own plan back.
    out = tmp_path / "cli"
    run_cli("lift", "--dt", "0.04", "--ros2", "--no-plots", "--no-mcap", "--out", out)
    assert (out / "lift.ros2.mcap").read_bytes() == path.read_bytes()
    back = m16ib.read_bag(path, topic="/joint_trajectory")
    np.testing.assert_array_equal(back.q, plan.q)
    np.testing.assert_array_equal(back.qdd, plan.qdd)


def test_bad_bags_are_refused_by_topic_message_and_field(tmp_path, ts, plan):
    js = ts.types["sensor_msgs/msg/JointState"]
    empty = np.array([], dtype=float)

    def stream(name, positions, stamps=None):
        stamps = stamps or [0.01 * k for k in range(len(positions))]
        msgs = [(int(1e9 + s * 1e9), js(header=header(ts, 1 + s), name=name, position=np.asarray(p, dtype=float),
                                        velocity=empty, effort=empty)) for s, p in zip(stamps, positions, strict=True)]
        return write_bag(tmp_path / f"bag{len(list(tmp_path.iterdir()))}", ts, [("/joint_states", "sensor_msgs/msg/JointState", msgs)])

    cases = [
        (stream(JOINTS, [[0.0] * 6, [0.1] * 5]), r"topic /joint_states, message 1: `position` has 5 values for 6 joint names"),
        (stream(JOINTS, [[0.0] * 6, [0.1] * 6, [0.2] * 6], stamps=[0.0, 0.1, 0.1]), r"message 2: `header.stamp` .* does not increase"),
        (stream(JOINTS, [[0.0] * 6, [0.1, np.nan, 0, 0, 0, 0]]), r"message 1: `position\[1\]` \(joint 2\) is NaN"),
        (stream(JOINTS[:5] + ["wrist"], [[0.0] * 6, [0.1] * 6]), r"message 0: `name` lacks the robot's joint `joint_6`"),
        (stream([f"j{k}" for k in range(10**6)], [[0.0] * 10**6, [0.0] * 10**6]), r"message 0: `name` has 1000000 joint names"),
    ]
    for bag, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            m16ib.read_bag(bag)
    # Not MCAP; truncated; a damaged chunk (its CRC); a topic of another type; two candidates.
    own = tmp_path / "own.ros2.mcap"
    plan.write_ros2(own)
    data = own.read_bytes()
    bad = tmp_path / "bad.mcap"
    for content, pattern in [
        (b"not a bag at all", "not an MCAP file"),
        (data[: len(data) // 2], "damaged|not a readable MCAP"),
        (data[:5000] + bytes([data[5000] ^ 0xFF]) + data[5001:], "damaged|not a readable MCAP|decoded"),
    ]:
        bad.write_bytes(content)
        with pytest.raises(ValueError, match=pattern):
            m16ib.read_bag(bad, topic="/joint_states")
    with pytest.raises(ValueError, match="topic /robot_description.*is of type std_msgs/msg/String"):
        m16ib.read_bag(own, topic="/robot_description")
    with pytest.raises(ValueError, match="several topics m16ib could read: /joint_trajectory"):
        m16ib.read_bag(own)
    # A schema in another encoding.
    from mcap.writer import Writer as McapWriter
    idl = tmp_path / "idl.mcap"
    with open(idl, "wb") as f:
        w = McapWriter(f)
        w.start(profile="ros2")
        sid = w.register_schema("sensor_msgs/msg/JointState", "ros2idl", b"module sensor_msgs {};")
        cid = w.register_channel("/joint_states", "cdr", sid)
        w.add_message(cid, 0, b"\x00\x01\x00\x00", 0)
        w.finish()
    with pytest.raises(ValueError, match="schema encoded as `ros2idl`"):
        m16ib.read_bag(idl)
    # The CLI: exit 2, nothing written.
    for bag, _ in cases[:2]:
        out = tmp_path / "never"
        run = run_cli("dynamics", "--bag", bag, "--out", out, check=False)
        assert run.returncode == 2 and "topic /joint_states, message" in run.stderr, run.stderr
        assert not out.exists()
