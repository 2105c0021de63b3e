//! The live view: a Foxglove WebSocket server fed on the recorder thread with the very messages
//! the recording holds (ROS 2 schemas, CDR), plus the scene drawn from the URDF's shapes, and
//! the camera that follows the active input (seed 001: the world view while the operator drives
//! the arm, the hand-eye view while they drive the gripper).
//!
//! Open the Foxglove app, connect to `ws://127.0.0.1:8765` (the port is printed), and in the
//! 3-D panel set the display frame to `view`.

use std::collections::HashMap;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Vector3,
};
use foxglove::{Channel, Context, RawChannel, Schema, WebSocketServerHandle};
use gauntlet_record::{JointStateMsg, Mirror};
use nalgebra::{Point3, UnitQuaternion};

/// Which camera the operator sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Camera {
    /// The whole workcell (the operator is driving the arm).
    World,
    /// The gripper's surroundings (the operator is driving the gripper).
    HandEye,
}

impl Camera {
    fn name(self) -> &'static str {
        match self {
            Camera::World => "world",
            Camera::HandEye => "hand-eye",
        }
    }
}

/// How long after a gripper command changes the hand-eye view stays on, s.
pub const HAND_EYE_HOLD_S: f64 = 2.0;

/// The camera for a gripper closure history: hand-eye while the gripper moves (closure strictly
/// between open and closed) or within [`HAND_EYE_HOLD_S`] of it having moved.
#[derive(Debug, Clone, Default)]
pub struct ActiveInput {
    last_closure: Option<f64>,
    moved_at: Option<f64>,
}

impl ActiveInput {
    /// Update with the gripper closure at `t` and return the camera.
    pub fn update(&mut self, t: f64, closure: f64) -> Camera {
        if self
            .last_closure
            .is_some_and(|c| (c - closure).abs() > 1e-9)
        {
            self.moved_at = Some(t);
        }
        self.last_closure = Some(closure);
        match self.moved_at {
            Some(m) if t - m <= HAND_EYE_HOLD_S => Camera::HandEye,
            _ => Camera::World,
        }
    }
}

/// A running live view.
pub struct LiveView {
    server: WebSocketServerHandle,
}

impl LiveView {
    /// The server's port.
    pub fn port(&self) -> u16 {
        self.server.port()
    }

    /// Stop the server.
    pub fn stop(self) {
        self.server.stop().wait_blocking();
    }
}

fn v3(x: f64, y: f64, z: f64) -> Option<Vector3> {
    Some(Vector3 { x, y, z })
}

fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Option<Pose> {
    let q = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    Some(Pose {
        position: v3(xyz[0], xyz[1], xyz[2]),
        orientation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// The robot's links as scene entities, from the URDF's visual shapes (collision shapes where a
/// link has no visual), each locked to its link's frame; the table, the object and the target.
pub fn scene(urdf: &str, object: Point3<f64>, target: Point3<f64>) -> Result<SceneUpdate> {
    let robot = urdf_rs::read_from_string(urdf).context("robot description for the live view")?;
    let mut entities = Vec::new();
    for link in &robot.links {
        let mut e = SceneEntity {
            frame_id: link.name.clone(),
            id: format!("link/{}", link.name),
            frame_locked: true,
            ..SceneEntity::default()
        };
        let shapes: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if link.visual.is_empty() {
            link.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect()
        } else {
            link.visual
                .iter()
                .map(|v| (&v.origin, &v.geometry))
                .collect()
        };
        for (origin, geometry) in shapes {
            let p = pose(*origin.xyz, *origin.rpy);
            let c = color(0.55, 0.62, 0.72, 1.0);
            match geometry {
                urdf_rs::Geometry::Box { size } => e.cubes.push(CubePrimitive {
                    pose: p,
                    size: v3(size[0], size[1], size[2]),
                    color: c,
                }),
                urdf_rs::Geometry::Cylinder { radius, length }
                | urdf_rs::Geometry::Capsule { radius, length } => {
                    e.cylinders.push(CylinderPrimitive {
                        pose: p,
                        size: v3(2.0 * radius, 2.0 * radius, *length),
                        bottom_scale: 1.0,
                        top_scale: 1.0,
                        color: c,
                    })
                }
                urdf_rs::Geometry::Sphere { radius } => e.spheres.push(SpherePrimitive {
                    pose: p,
                    size: v3(2.0 * radius, 2.0 * radius, 2.0 * radius),
                    color: c,
                }),
                // Meshes need the mesh files; Gauntlet's descriptions use primitives.
                urdf_rs::Geometry::Mesh { .. } => {}
            }
        }
        entities.push(e);
    }
    const OBJECT: f64 = 0.04;
    let table_top = object.z - OBJECT / 2.0;
    entities.push(SceneEntity {
        frame_id: "base_link".into(),
        id: "table".into(),
        cubes: vec![CubePrimitive {
            pose: pose([0.2, 0.0, table_top - 0.02], [0.0; 3]),
            size: v3(1.2, 1.0, 0.04),
            color: color(0.6, 0.45, 0.3, 1.0),
        }],
        ..SceneEntity::default()
    });
    entities.push(SceneEntity {
        frame_id: "object".into(),
        id: "object".into(),
        frame_locked: true,
        cubes: vec![CubePrimitive {
            pose: pose([0.0; 3], [0.0; 3]),
            size: v3(OBJECT, OBJECT, OBJECT),
            color: color(0.85, 0.2, 0.2, 1.0),
        }],
        ..SceneEntity::default()
    });
    entities.push(SceneEntity {
        frame_id: "base_link".into(),
        id: "target".into(),
        spheres: vec![SpherePrimitive {
            pose: pose([target.x, target.y, target.z], [0.0; 3]),
            size: v3(0.02, 0.02, 0.02),
            color: color(0.2, 0.8, 0.3, 0.6),
        }],
        ..SceneEntity::default()
    });
    Ok(SceneUpdate {
        deletions: Vec::new(),
        entities,
    })
}

/// Feeds the server from the recorder thread.
struct FoxgloveMirror {
    ctx: Arc<Context>,
    channels: HashMap<String, Arc<RawChannel>>,
    scene: Channel<SceneUpdate>,
    scene_msg: SceneUpdate,
    view_tf: Channel<FrameTransforms>,
    view: Arc<RawChannel>,
    active: ActiveInput,
    camera: Option<Camera>,
    description: Option<Vec<u8>>,
    last_refresh_ns: Option<u64>,
}

impl FoxgloveMirror {
    fn publish_view(&mut self, camera: Camera, ns: u64) {
        let parent = match camera {
            Camera::World => "base_link",
            Camera::HandEye => "tcp",
        };
        // The world view looks at the middle of the workcell; the hand-eye view rides on the
        // tool frame.
        let at = match camera {
            Camera::World => v3(0.25, 0.0, 0.1),
            Camera::HandEye => v3(0.0, 0.0, 0.0),
        };
        self.view_tf.log(&FrameTransforms {
            transforms: vec![FrameTransform {
                timestamp: None,
                parent_frame_id: parent.into(),
                child_frame_id: "view".into(),
                translation: at,
                rotation: Some(Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 1.0,
                }),
            }],
        });
        let json = format!(
            "{{\"t\":{},\"camera\":\"{}\",\"active_input\":\"{}\"}}",
            gauntlet_core::clock::seconds(ns),
            camera.name(),
            match camera {
                Camera::World => "arm",
                Camera::HandEye => "gripper",
            }
        );
        self.view.log(json.as_bytes());
    }
}

impl Mirror for FoxgloveMirror {
    fn channel(&mut self, topic: &str, schema: &str, definition: &str) {
        let built = self
            .ctx
            .channel_builder(topic)
            .message_encoding("cdr")
            .schema(Schema::new(
                schema.to_owned(),
                "ros2msg",
                definition.as_bytes().to_vec(),
            ))
            .build_raw();
        if let Ok(c) = built {
            self.channels.insert(topic.to_owned(), c);
        }
    }

    fn message(&mut self, topic: &str, ns: u64, data: &[u8]) {
        if let Some(c) = self.channels.get(topic) {
            c.log(data);
        }
        if topic == gauntlet_record::topic::ROBOT_DESCRIPTION {
            self.description = Some(data.to_vec());
        }
        if topic == "/gripper"
            && let Ok(g) = JointStateMsg::decode(data)
            && let Some(closure) = g.position.first()
        {
            let camera = self
                .active
                .update(gauntlet_core::clock::seconds(ns), *closure);
            if self.camera != Some(camera) {
                self.camera = Some(camera);
                self.publish_view(camera, ns);
            }
        }
        // Once a second of run time: the scene, the description and the view again, for
        // viewers that connected late.
        if self.last_refresh_ns.is_none_or(|l| ns >= l + 1_000_000_000) {
            self.last_refresh_ns = Some(ns);
            self.scene.log(&self.scene_msg);
            if let (Some(d), Some(c)) = (
                &self.description,
                self.channels.get(gauntlet_record::topic::ROBOT_DESCRIPTION),
            ) {
                c.log(d);
            }
            if let Some(camera) = self.camera {
                self.publish_view(camera, ns);
            }
        }
    }
}

/// Start a live view server on `host:port` (port 0: any free port) for a robot described by
/// `urdf`, with the object starting at `object` and the target at `target` (base frame, m).
pub fn start(
    host: &str,
    port: u16,
    urdf: &str,
    object: Point3<f64>,
    target: Point3<f64>,
) -> Result<(LiveView, Box<dyn Mirror>)> {
    let ctx = Context::new();
    let server = ctx
        .websocket_server()
        .name(format!("Gauntlet {}", env!("CARGO_PKG_VERSION")))
        .bind(host, port)
        .start_blocking()
        .with_context(|| format!("starting the live view server on {host}:{port}"))?;
    let scene_channel = ctx.channel_builder("/scene").build::<SceneUpdate>();
    let view_tf = ctx.channel_builder("/view/tf").build::<FrameTransforms>();
    let view = ctx
        .channel_builder("/view")
        .message_encoding("json")
        .schema(Schema::new(
            "gauntlet.View",
            "jsonschema",
            br#"{"type":"object","properties":{"t":{"type":"number"},"camera":{"type":"string","enum":["world","hand-eye"]},"active_input":{"type":"string","enum":["arm","gripper"]}}}"#.to_vec(),
        ))
        .build_raw()
        .context("live view channel /view")?;
    let mirror = FoxgloveMirror {
        ctx,
        channels: HashMap::new(),
        scene: scene_channel,
        scene_msg: scene(urdf, object, target)?,
        view_tf,
        view,
        active: ActiveInput::default(),
        camera: None,
        description: None,
        last_refresh_ns: None,
    };
    Ok((LiveView { server }, Box::new(mirror)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_follows_the_active_input() {
        let mut a = ActiveInput::default();
        assert_eq!(a.update(0.0, 0.0), Camera::World);
        assert_eq!(a.update(1.0, 0.0), Camera::World);
        assert_eq!(a.update(1.1, 0.3), Camera::HandEye);
        assert_eq!(a.update(1.2, 1.0), Camera::HandEye);
        assert_eq!(a.update(1.2 + HAND_EYE_HOLD_S - 0.01, 1.0), Camera::HandEye);
        assert_eq!(a.update(1.3 + HAND_EYE_HOLD_S, 1.0), Camera::World);
    }

    #[test]
    fn the_scene_has_every_link_and_the_workcell() {
        let s = scene(
            crate::config::DEFAULT_URDF,
            Point3::new(0.3, 0.0, 0.05),
            Point3::new(0.3, 0.2, 0.05),
        )
        .expect("scene");
        let ids: Vec<&str> = s.entities.iter().map(|e| e.id.as_str()).collect();
        for id in [
            "link/base_link",
            "link/wrist_3_link",
            "table",
            "object",
            "target",
        ] {
            assert!(ids.contains(&id), "{id} missing from {ids:?}");
        }
        let shapes: usize = s
            .entities
            .iter()
            .map(|e| e.cubes.len() + e.cylinders.len() + e.spheres.len())
            .sum();
        assert!(shapes >= 10, "{shapes}");
    }
}
