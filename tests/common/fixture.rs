//! Object sets written by the tests: a tiny one in the homework layout (a textured OBJ visual and a
//! two-part convex-decomposition collision OBJ behind a `model.urdf`), and single primitive boxes.
#![allow(dead_code)]

use std::path::Path;

/// The texture's colour.
pub const TEXTURE_RGB: [u8; 3] = [30, 160, 220];
/// Half sizes of the fixture box (m).
pub const HALF_M: [f64; 3] = [0.03, 0.03, 0.02];

/// OBJ text of an axis-aligned box centred at `c` with half sizes `h`, per-face normals and uvs.
pub fn box_obj(c: [f64; 3], h: [f64; 3], first_vertex: usize, with_uv: bool) -> String {
    let mut s = String::new();
    for i in 0..8 {
        let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
        let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
        let sz = if i & 4 == 0 { -1.0 } else { 1.0 };
        s += &format!(
            "v {} {} {}\n",
            c[0] + sx * h[0],
            c[1] + sy * h[1],
            c[2] + sz * h[2]
        );
    }
    // Faces as (normal, corner indices counter-clockwise from outside).
    let faces: [([i32; 3], [usize; 4]); 6] = [
        ([1, 0, 0], [1, 3, 7, 5]),
        ([-1, 0, 0], [0, 4, 6, 2]),
        ([0, 1, 0], [2, 6, 7, 3]),
        ([0, -1, 0], [0, 1, 5, 4]),
        ([0, 0, 1], [4, 5, 7, 6]),
        ([0, 0, -1], [0, 2, 3, 1]),
    ];
    if with_uv {
        s += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    }
    for (f, (n, corners)) in faces.iter().enumerate() {
        s += &format!("vn {} {} {}\n", n[0], n[1], n[2]);
        let normal_index = first_vertex / 8 * 6 + f + 1;
        let refs: Vec<String> = corners
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let vi = first_vertex + v + 1;
                if with_uv {
                    format!("{vi}/{}/{normal_index}", k + 1)
                } else {
                    format!("{vi}//{normal_index}")
                }
            })
            .collect();
        s += &format!("f {}\n", refs.join(" "));
    }
    s
}

/// Writes `<dir>/Fixture/{model.urdf, textured.obj, textured.mtl, texture_map.png, collision.obj}`;
/// the URDF's robot is called `model.urdf`, as in the homework's files.
pub fn write_homework_object(dir: &Path) {
    let obj_dir = dir.join("Fixture");
    std::fs::create_dir_all(&obj_dir).unwrap();
    let texture = image::RgbImage::from_pixel(4, 4, image::Rgb(TEXTURE_RGB));
    texture.save(obj_dir.join("texture_map.png")).unwrap();
    std::fs::write(
        obj_dir.join("textured.mtl"),
        "newmtl skin\nKd 1 1 1\nmap_Kd texture_map.png\n",
    )
    .unwrap();
    let visual = format!(
        "mtllib textured.mtl\no body\nusemtl skin\n{}",
        box_obj([0.0; 3], HALF_M, 0, true)
    );
    std::fs::write(obj_dir.join("textured.obj"), visual).unwrap();
    // Two convex parts: the lower and the upper half of the box.
    let half = [HALF_M[0], HALF_M[1], HALF_M[2] / 2.0];
    let collision = format!(
        "o part_0\n{}o part_1\n{}",
        box_obj([0.0, 0.0, -half[2]], half, 0, false),
        box_obj([0.0, 0.0, half[2]], half, 8, false)
    );
    std::fs::write(obj_dir.join("collision.obj"), collision).unwrap();
    let urdf = r#"<?xml version="1.0"?>
<robot name="model.urdf">
  <link name="baseLink">
    <contact><lateral_friction value="0.9"/></contact>
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="textured.obj" scale="1 1 1"/></geometry>
      <material name="white"><color rgba="1 1 1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="collision.obj" scale="1 1 1"/></geometry>
    </collision>
  </link>
</robot>
"#;
    std::fs::write(obj_dir.join("model.urdf"), urdf).unwrap();
}

/// `n` flat grey 128 x 128 label images of the hammer in `dir` with labels.json (homework format),
/// grasps spread along a row at `angle_deg`: enough for a training run of an epoch or two.
pub fn write_flat_labels_at(dir: &Path, n: u32, angle_deg: f64) {
    std::fs::create_dir_all(dir).unwrap();
    let mut list = Vec::new();
    for i in 0..n {
        let img = image::RgbImage::from_pixel(128, 128, image::Rgb([90, 90, 95 + i as u8]));
        img.save(dir.join(format!("YcbHammer_{i}_rgb.png")))
            .unwrap();
        list.push(serde_json::json!([30 + 5 * i, 40, angle_deg]));
    }
    std::fs::write(
        dir.join("labels.json"),
        serde_json::json!({ "YcbHammer": list }).to_string(),
    )
    .unwrap();
}

/// [`write_flat_labels_at`] with horizontal grasps.
pub fn write_flat_labels(dir: &Path, n: u32) {
    write_flat_labels_at(dir, n, 0.0);
}

/// Writes `<dir>/<name>/model.urdf`: one box of `size_m` and `mass_kg` with friction `friction`.
pub fn write_box_object(dir: &Path, name: &str, size_m: [f64; 3], mass_kg: f64, friction: f64) {
    let [x, y, z] = size_m;
    let i = |a: f64, b: f64| mass_kg * (a * a + b * b) / 12.0;
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="model.urdf">
  <link name="base_link">
    <contact><lateral_friction value="{friction}"/><restitution value="0"/></contact>
    <inertial><origin xyz="0 0 0"/><mass value="{mass_kg}"/>
      <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>
    <visual><geometry><box size="{x} {y} {z}"/></geometry></visual>
    <collision><geometry><box size="{x} {y} {z}"/></geometry></collision>
  </link>
</robot>
"#,
        i(y, z),
        i(x, z),
        i(x, y)
    );
    std::fs::create_dir_all(dir.join(name)).unwrap();
    std::fs::write(dir.join(name).join("model.urdf"), urdf).unwrap();
}
