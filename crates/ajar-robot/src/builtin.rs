//! The built-in Stretch RE2 with the dex wrist, written from the official nominal URDF
//! (`stretch_description_RE2V0_tool_stretch_dex_wrist.urdf`, hello-robot/stretch_urdf, Clear BSD)
//! so that no file is needed at run time.
//!
//! The joint table below carries the URDF's joint origins, axes and limits digit for digit (a test
//! compares it with the file when `../shared` is present). Collision shapes are ours: the URDF's
//! are meshes, so each link gets boxes and cylinders sized from the robot's published dimensions,
//! authored in base_link at the all-zero configuration (easier to read than each link's rotated
//! frame) and moved into link frames when the model is built.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use ajar_core::isometry_from_xyz_rpy;
use ajar_core::Shape;

use crate::tree::{Joint, JointKind, KinematicTree, Link, PositionLimits};

struct JointRow {
    name: &'static str,
    kind: JointKind,
    parent: &'static str,
    child: &'static str,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: [f64; 3],
    limits: Option<(f64, f64)>,
}

/// Name of the built-in model.
pub const BUILTIN_NAME: &str = "stretch_re2_dex_wrist (built-in, nominal)";

/// The built-in kinematic tree (no collision shapes; [`crate::StretchModel`] adds them).
pub(crate) fn builtin_tree() -> KinematicTree {
    let link_index = |name: &str| {
        LINKS
            .iter()
            .position(|l| *l == name)
            .expect("built-in table is consistent")
    };
    let links = LINKS
        .iter()
        .map(|name| Link {
            name: name.to_string(),
            collision: Vec::new(),
        })
        .collect();
    let joints = JOINTS
        .iter()
        .map(|row| Joint {
            name: row.name.to_string(),
            kind: row.kind,
            parent: link_index(row.parent),
            child: link_index(row.child),
            origin: isometry_from_xyz_rpy(row.xyz, row.rpy),
            axis: nalgebra::Unit::new_normalize(Vector3::from(row.axis)),
            limits: row
                .limits
                .map(|(lower, upper)| PositionLimits { lower, upper }),
        })
        .collect();
    KinematicTree::new(BUILTIN_NAME, links, joints, "built-in model")
        .expect("the built-in model is valid")
}

// The URDF writes pi/2 as 1.5708 and pi as 3.1416; the table keeps its digits on purpose, since
// the model must agree with the file, not with the exact constants.
#[allow(clippy::approx_constant)]
const JOINTS: &[JointRow] = &[
    JointRow {
        name: "joint_right_wheel",
        kind: JointKind::Continuous,
        parent: "base_link",
        child: "link_right_wheel",
        xyz: [0.0, -0.17035, 0.0508],
        rpy: [-1.5708, 1.2717e-16, 4.8006e-17],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_left_wheel",
        kind: JointKind::Continuous,
        parent: "base_link",
        child: "link_left_wheel",
        xyz: [0.0, 0.17035, 0.0508],
        rpy: [-1.5708, 2.6317e-16, -8.2057e-19],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "caster_joint",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "caster_link",
        xyz: [-0.245, 0.0, 0.032],
        rpy: [-1.5707963267948966, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_mast",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "link_mast",
        xyz: [-0.067, 0.135, 0.0284],
        rpy: [1.5708, 0.0, 4.8006e-17],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_lift",
        kind: JointKind::Prismatic,
        parent: "link_mast",
        child: "link_lift",
        xyz: [-0.037385, 0.1666, 0.0],
        rpy: [-1.5708, 1.5708, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: Some((0.0, 1.1)),
    },
    JointRow {
        name: "joint_arm_l4",
        kind: JointKind::Fixed,
        parent: "link_lift",
        child: "link_arm_l4",
        xyz: [-0.2547, 0.0, 0.0],
        rpy: [1.5708, 2.4721e-15, -1.5708],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_arm_l3",
        kind: JointKind::Prismatic,
        parent: "link_arm_l4",
        child: "link_arm_l3",
        xyz: [0.0, 0.0, 0.013],
        rpy: [
            7.68831233799385e-30,
            2.36716479416092e-30,
            2.29652732251143e-17,
        ],
        axis: [0.0, 0.0, 1.0],
        limits: Some((0.0, 0.13)),
    },
    JointRow {
        name: "joint_arm_l2",
        kind: JointKind::Prismatic,
        parent: "link_arm_l3",
        child: "link_arm_l2",
        xyz: [0.0, 0.0, 0.013],
        rpy: [0.0, 1.57655765344625e-30, -1.66533453693773e-16],
        axis: [0.0, 0.0, 1.0],
        limits: Some((0.0, 0.13)),
    },
    JointRow {
        name: "joint_arm_l1",
        kind: JointKind::Prismatic,
        parent: "link_arm_l2",
        child: "link_arm_l1",
        xyz: [0.0, 0.0, 0.0129999999999981],
        rpy: [
            -7.63746778746202e-30,
            -7.88860905221012e-31,
            1.11022302462516e-16,
        ],
        axis: [0.0, 0.0, 1.0],
        limits: Some((0.0, 0.13)),
    },
    JointRow {
        name: "joint_arm_l0",
        kind: JointKind::Prismatic,
        parent: "link_arm_l1",
        child: "link_arm_l0",
        xyz: [0.0, 0.0, -0.0137499999991968],
        rpy: [
            7.63746778746202e-30,
            -3.80121128864402e-15,
            2.62707547767438e-15,
        ],
        axis: [0.0, 0.0, 1.0],
        limits: Some((0.0, 0.13)),
    },
    JointRow {
        name: "joint_wrist_yaw",
        kind: JointKind::Revolute,
        parent: "link_arm_l0",
        child: "link_wrist_yaw",
        xyz: [0.0830000000000654, -0.0307500000000129, 0.0],
        rpy: [1.5708, 4.2595e-14, 2.6415e-15],
        axis: [0.0, 0.0, -1.0],
        limits: Some((-1.75, 4.0)),
    },
    JointRow {
        name: "joint_head",
        kind: JointKind::Fixed,
        parent: "link_mast",
        child: "link_head",
        xyz: [0.0, 1.33, 0.0],
        rpy: [1.5707963267949, -1.5707963267949, 3.1416],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_head_pan",
        kind: JointKind::Revolute,
        parent: "link_head",
        child: "link_head_pan",
        xyz: [0.135, 0.0731000000000001, -0.00319621125547975],
        rpy: [0.0, 0.0, 1.5707963267949],
        axis: [0.0, 0.0, 1.0],
        limits: Some((-3.9, 1.5)),
    },
    JointRow {
        name: "joint_head_tilt",
        kind: JointKind::Revolute,
        parent: "link_head_pan",
        child: "link_head_tilt",
        xyz: [
            -0.00130000001785262,
            0.0277624999926072,
            -0.0533107920897029,
        ],
        rpy: [1.5707963267949, 3.36459255518345e-15, -8.42914893687103e-17],
        axis: [0.0, 0.0, 1.0],
        limits: Some((-1.53, 0.79)),
    },
    JointRow {
        name: "joint_aruco_right_base",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "link_aruco_right_base",
        xyz: [-0.0015028, -0.1304972, 0.1597482],
        rpy: [0.0, 0.0, -1.5707963267949],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_aruco_left_base",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "link_aruco_left_base",
        xyz: [-0.00500000000000014, 0.1304972, 0.1597482],
        rpy: [0.0, 0.0, -1.5707963267949],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_aruco_shoulder",
        kind: JointKind::Fixed,
        parent: "link_lift",
        child: "link_aruco_shoulder",
        xyz: [-0.0133768876375287, 0.0558540528812078, 0.0861368272417975],
        rpy: [-1.53998860117704e-29, 3.55962409571165e-15, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_aruco_top_wrist",
        kind: JointKind::Fixed,
        parent: "link_arm_l0",
        child: "link_aruco_top_wrist",
        xyz: [0.0472500000000019, 0.0292850000000015, 0.0],
        rpy: [1.5707963267949, -8.03728587323464e-15, 3.14159265358979],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_aruco_inner_wrist",
        kind: JointKind::Fixed,
        parent: "link_arm_l0",
        child: "link_aruco_inner_wrist",
        xyz: [0.0472499999999947, -0.0119000000000034, -0.0272499999991938],
        rpy: [3.14159265358979, 4.23377442363088e-14, 3.14159265358979],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_joint",
        kind: JointKind::Fixed,
        parent: "link_head_tilt",
        child: "camera_bottom_screw_frame",
        xyz: [0.03, -0.0122, 0.0182],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_link_joint",
        kind: JointKind::Fixed,
        parent: "camera_bottom_screw_frame",
        child: "camera_link",
        xyz: [0.010600000000000002, 0.0175, 0.0125],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_depth_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_depth_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_depth_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_depth_frame",
        child: "camera_depth_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_infra1_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_infra1_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_infra1_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_infra1_frame",
        child: "camera_infra1_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_infra2_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_infra2_frame",
        xyz: [0.0, -0.05, 0.0],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_infra2_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_infra2_frame",
        child: "camera_infra2_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_color_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_color_frame",
        xyz: [0.0, 0.015, 0.0],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_color_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_color_frame",
        child: "camera_color_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_accel_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_accel_frame",
        xyz: [-0.01174, -0.00552, 0.0051],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_accel_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_accel_frame",
        child: "camera_accel_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_gyro_joint",
        kind: JointKind::Fixed,
        parent: "camera_link",
        child: "camera_gyro_frame",
        xyz: [-0.01174, -0.00552, 0.0051],
        rpy: [0.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "camera_gyro_optical_joint",
        kind: JointKind::Fixed,
        parent: "camera_gyro_frame",
        child: "camera_gyro_optical_frame",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-1.5707963267948966, 0.0, -1.5707963267948966],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_laser",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "laser",
        xyz: [0.004, 0.0, 0.1664],
        rpy: [0.0, 0.0, 3.1416],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_base_imu",
        kind: JointKind::Fixed,
        parent: "base_link",
        child: "base_imu",
        xyz: [-0.12838, 0.0031592, 0.1474],
        rpy: [-3.1416, 0.0, -1.5708],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_respeaker",
        kind: JointKind::Fixed,
        parent: "link_mast",
        child: "respeaker_base",
        xyz: [0.0, 1.37236408874452, 0.00303065898329655],
        rpy: [-1.5707963267949, -0.698131700797725, 4.93295812652799e-16],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_wrist_yaw_bottom",
        kind: JointKind::Fixed,
        parent: "link_wrist_yaw",
        child: "link_wrist_yaw_bottom",
        xyz: [0.0, 0.0, 0.0],
        rpy: [-3.14159265358979, 1.13367999021379e-14, 1.57079632679489],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_wrist_pitch",
        kind: JointKind::Revolute,
        parent: "link_wrist_yaw_bottom",
        child: "link_wrist_pitch",
        xyz: [0.0, -0.0195500000000002, -0.0247499999999984],
        rpy: [1.5707963267949, -8.12895570882604e-15, -3.14159265358979],
        axis: [0.0, 0.0, -1.0],
        limits: Some((-1.57, 0.56)),
    },
    JointRow {
        name: "joint_wrist_roll",
        kind: JointKind::Revolute,
        parent: "link_wrist_pitch",
        child: "link_wrist_roll",
        xyz: [-0.0188587444076125, -0.0239999999998942, 0.01955],
        rpy: [3.14159265358979, 1.5707963267949, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: Some((-3.14, 3.14)),
    },
    JointRow {
        name: "joint_straight_gripper",
        kind: JointKind::Fixed,
        parent: "link_wrist_roll",
        child: "link_straight_gripper",
        xyz: [0.0, 0.0, 0.0155],
        rpy: [
            3.54987407349455e-30,
            3.24021254484265e-20,
            -3.14159265358979,
        ],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_gripper_finger_right",
        kind: JointKind::Revolute,
        parent: "link_straight_gripper",
        child: "link_gripper_finger_right",
        xyz: [-0.018599, 0.003, 0.033689],
        rpy: [1.5708, 1.5708, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: Some((-0.6, 0.6)),
    },
    JointRow {
        name: "joint_gripper_fingertip_right",
        kind: JointKind::Fixed,
        parent: "link_gripper_finger_right",
        child: "link_gripper_fingertip_right",
        xyz: [-0.190596948563868, -0.015, 0.0],
        rpy: [-1.57079632679483, -3.43320051448326e-14, 0.540456056432235],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_gripper_finger_left",
        kind: JointKind::Revolute,
        parent: "link_straight_gripper",
        child: "link_gripper_finger_left",
        xyz: [0.018599, 0.003, 0.033689],
        rpy: [1.5708, -1.5708, 0.0],
        axis: [0.0, 0.0, -1.0],
        limits: Some((-0.6, 0.6)),
    },
    JointRow {
        name: "joint_gripper_fingertip_left",
        kind: JointKind::Fixed,
        parent: "link_gripper_finger_left",
        child: "link_gripper_fingertip_left",
        xyz: [0.190596948563868, -0.015, 0.0],
        rpy: [1.57079632679496, 4.51275387511463e-14, 2.60113659715756],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
    JointRow {
        name: "joint_grasp_center",
        kind: JointKind::Fixed,
        parent: "link_straight_gripper",
        child: "link_grasp_center",
        xyz: [0.0, 0.0, 0.23],
        rpy: [-1.5707963267949, -1.5707963267949, 0.0],
        axis: [0.0, 0.0, 1.0],
        limits: None,
    },
];
const LINKS: &[&str] = &[
    "base_link",
    "link_right_wheel",
    "link_left_wheel",
    "caster_link",
    "link_mast",
    "link_lift",
    "link_arm_l4",
    "link_arm_l3",
    "link_arm_l2",
    "link_arm_l1",
    "link_arm_l0",
    "link_wrist_yaw",
    "link_head",
    "link_head_pan",
    "link_head_tilt",
    "link_aruco_right_base",
    "link_aruco_left_base",
    "link_aruco_shoulder",
    "link_aruco_top_wrist",
    "link_aruco_inner_wrist",
    "camera_bottom_screw_frame",
    "camera_link",
    "camera_depth_frame",
    "camera_depth_optical_frame",
    "camera_infra1_frame",
    "camera_infra1_optical_frame",
    "camera_infra2_frame",
    "camera_infra2_optical_frame",
    "camera_color_frame",
    "camera_color_optical_frame",
    "camera_accel_frame",
    "camera_accel_optical_frame",
    "camera_gyro_frame",
    "camera_gyro_optical_frame",
    "laser",
    "base_imu",
    "respeaker_base",
    "link_wrist_yaw_bottom",
    "link_wrist_pitch",
    "link_wrist_roll",
    "link_straight_gripper",
    "link_gripper_finger_right",
    "link_gripper_fingertip_right",
    "link_gripper_finger_left",
    "link_gripper_fingertip_left",
    "link_grasp_center",
];

/// Collision primitives as (link, shape, base_from_shape at the all-zero configuration).
///
/// At zero the arm points along -y at lift height 0.195 m, the gripper hangs from the wrist with
/// its fingers along -y, and the head looks forward. Sizes are the robot's outline rounded up by a
/// centimetre or so: good for planning margins, not for contact simulation of the fingers' pads.
pub(crate) fn collision_shapes_at_zero() -> Vec<(&'static str, Shape, Isometry3<f64>)> {
    let boxed = |link, centre: [f64; 3], half: [f64; 3]| {
        (
            link,
            Shape::Box {
                half_extents: Vector3::from(half),
            },
            Isometry3::translation(centre[0], centre[1], centre[2]),
        )
    };
    // Cylinders stand along z unless turned: `along_y` lays one along the base's y axis.
    let along_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let cylinder = |link, centre: [f64; 3], radius, half_height, rotation: UnitQuaternion<f64>| {
        (
            link,
            Shape::Cylinder {
                radius,
                half_height,
            },
            Isometry3::from_parts(Translation3::new(centre[0], centre[1], centre[2]), rotation),
        )
    };
    let upright = UnitQuaternion::identity();
    // Telescoping segments: each starts at its link origin (y_i) and runs 0.25 m back along +y;
    // inner segments are a little thinner.
    let segment = |link, y_origin: f64, shrink: f64| {
        boxed(
            link,
            [-0.1044, y_origin + 0.125, 0.195],
            [0.024 - shrink, 0.125, 0.02 - shrink],
        )
    };
    vec![
        boxed("base_link", [-0.12, 0.0, 0.11], [0.165, 0.17, 0.08]),
        cylinder("laser", [0.004, 0.0, 0.19], 0.035, 0.025, upright),
        cylinder(
            "link_right_wheel",
            [0.0, -0.17035, 0.0508],
            0.0508,
            0.0125,
            along_y,
        ),
        cylinder(
            "link_left_wheel",
            [0.0, 0.17035, 0.0508],
            0.0508,
            0.0125,
            along_y,
        ),
        (
            "caster_link",
            Shape::Sphere { radius: 0.032 },
            Isometry3::translation(-0.245, 0.0, 0.032),
        ),
        boxed("link_mast", [-0.067, 0.135, 0.77], [0.03, 0.045, 0.59]),
        boxed("link_lift", [-0.075, 0.125, 0.24], [0.06, 0.07, 0.07]),
        segment("link_arm_l4", -0.1197, 0.0),
        segment("link_arm_l3", -0.1327, 0.002),
        segment("link_arm_l2", -0.1457, 0.004),
        segment("link_arm_l1", -0.1587, 0.006),
        boxed("link_arm_l0", [-0.055, -0.15, 0.185], [0.055, 0.02, 0.03]),
        cylinder(
            "link_wrist_yaw",
            [-0.0214, -0.145, 0.15],
            0.02,
            0.02,
            upright,
        ),
        boxed(
            "link_wrist_pitch",
            [-0.03, -0.15, 0.125],
            [0.025, 0.025, 0.02],
        ),
        cylinder(
            "link_wrist_roll",
            [-0.0214, -0.17, 0.1155],
            0.025,
            0.01,
            along_y,
        ),
        boxed(
            "link_straight_gripper",
            [-0.0214, -0.22, 0.1155],
            [0.03, 0.04, 0.025],
        ),
        boxed(
            "link_gripper_finger_right",
            [-0.047, -0.31, 0.1185],
            [0.008, 0.095, 0.01],
        ),
        boxed(
            "link_gripper_finger_left",
            [0.005, -0.31, 0.1185],
            [0.008, 0.095, 0.01],
        ),
        boxed(
            "link_gripper_fingertip_right",
            [-0.052, -0.405, 0.1185],
            [0.008, 0.015, 0.012],
        ),
        boxed(
            "link_gripper_fingertip_left",
            [0.010, -0.405, 0.1185],
            [0.008, 0.015, 0.012],
        ),
        boxed("link_head", [-0.05, 0.09, 1.37], [0.06, 0.08, 0.02]),
        boxed("link_head_pan", [0.0, 0.0, 1.345], [0.04, 0.04, 0.015]),
        boxed("link_head_tilt", [0.035, 0.0, 1.29], [0.03, 0.05, 0.055]),
    ]
}
