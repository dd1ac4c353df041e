//! Every number a URDF or mesh gives must be finite and in range, and the error names the file, the
//! link and the element; a URDF nested thousands deep is an error, not a stack overflow; an object
//! with no geometry cannot be placed and says so instead of panicking.

use crate::common;

use pickmap::scene::ObjectSet;
use pickmap::scene::setup::{SetupError, StaticScene};
use pickmap::scene::urdf::load_urdf;

const BRICK: &str = r#"<?xml version="1.0"?>
<robot name="Brick">
  <link name="body">
    <contact><lateral_friction value="0.8"/><restitution value="0"/></contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
      <material name="m"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
    </collision>
  </link>
</robot>
"#;

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn bad_numbers_are_errors_naming_file_link_and_element() {
    let dir = common::temp_dir("urdf-numbers");
    assert!(load_urdf(&write(dir.path(), "good.urdf", BRICK)).is_ok());
    let collision_box = r#"<collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>"#;
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "mass zero",
            BRICK.replace(r#"mass value="0.1""#, r#"mass value="0""#),
            "mass",
        ),
        (
            "mass negative",
            BRICK.replace(r#"mass value="0.1""#, r#"mass value="-1""#),
            "mass",
        ),
        (
            "mass NaN",
            BRICK.replace(r#"mass value="0.1""#, r#"mass value="NaN""#),
            "mass",
        ),
        (
            "inertia negative",
            BRICK.replace(r#"ixx="1e-4""#, r#"ixx="-1""#),
            "inertia",
        ),
        (
            "box zero",
            BRICK.replace(
                collision_box,
                &collision_box.replace("0.05 0.06 0.07", "0 0.06 0.07"),
            ),
            "collision/geometry/box",
        ),
        (
            "box negative",
            BRICK.replace(
                collision_box,
                &collision_box.replace("0.05 0.06 0.07", "0.05 -0.06 0.07"),
            ),
            "collision/geometry/box",
        ),
        (
            "box NaN",
            BRICK.replace(
                collision_box,
                &collision_box.replace("0.05 0.06 0.07", "NaN 0.06 0.07"),
            ),
            "collision/geometry/box",
        ),
        (
            "box two numbers",
            BRICK.replace(
                collision_box,
                &collision_box.replace("0.05 0.06 0.07", "0.05 0.06"),
            ),
            "collision/geometry/box",
        ),
        (
            "cylinder radius zero",
            BRICK.replace(
                collision_box,
                &collision_box.replace(
                    r#"<box size="0.05 0.06 0.07"/>"#,
                    r#"<cylinder radius="0" length="0.1"/>"#,
                ),
            ),
            "collision/geometry/cylinder",
        ),
        (
            "cylinder length zero",
            BRICK.replace(
                collision_box,
                &collision_box.replace(
                    r#"<box size="0.05 0.06 0.07"/>"#,
                    r#"<cylinder radius="0.03" length="0"/>"#,
                ),
            ),
            "collision/geometry/cylinder",
        ),
        (
            "sphere NaN",
            BRICK.replace(
                collision_box,
                &collision_box.replace(
                    r#"<box size="0.05 0.06 0.07"/>"#,
                    r#"<sphere radius="NaN"/>"#,
                ),
            ),
            "collision/geometry/sphere",
        ),
        (
            "mesh scale zero",
            BRICK.replace(
                collision_box,
                &collision_box.replace(
                    r#"<box size="0.05 0.06 0.07"/>"#,
                    r#"<mesh filename="part.obj" scale="0 1 1"/>"#,
                ),
            ),
            "collision/geometry/mesh",
        ),
        (
            "origin NaN",
            BRICK.replace(
                collision_box,
                &collision_box.replace(r#"xyz="0 0 0""#, r#"xyz="0 NaN 0""#),
            ),
            "collision/origin",
        ),
        (
            "friction negative",
            BRICK.replace(
                r#"lateral_friction value="0.8""#,
                r#"lateral_friction value="-0.5""#,
            ),
            "contact/lateral_friction",
        ),
        (
            "restitution above 1",
            BRICK.replace(r#"restitution value="0""#, r#"restitution value="2""#),
            "contact/restitution",
        ),
        (
            "colour infinite",
            BRICK.replace(r#"rgba="0.5 0.5 0.5 1""#, r#"rgba="inf 0.5 0.5 1""#),
            "visual/material/color",
        ),
    ];
    for (what, text, element) in cases {
        let path = write(dir.path(), "bad.urdf", &text);
        let err = match load_urdf(&path) {
            Ok(_) => panic!("{what}: loaded"),
            Err(e) => e.to_string(),
        };
        assert!(
            err.contains(&path.display().to_string())
                && err.contains("link 'body'")
                && err.contains(element),
            "{what}: {err}"
        );
    }
}

#[test]
fn a_mesh_with_a_nan_vertex_or_only_degenerate_triangles_is_an_error() {
    let dir = common::temp_dir("urdf-mesh-numbers");
    let with_mesh = BRICK.replace(
        r#"<collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>"#,
        r#"<collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="part.obj"/></geometry>"#,
    );
    let urdf = write(dir.path(), "model.urdf", &with_mesh);
    let cases = [
        (
            "good",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n",
            None,
        ),
        (
            "NaN vertex",
            "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
            Some("finite"),
        ),
        (
            "repeated vertex",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 3\n",
            Some("twice"),
        ),
        (
            "zero area",
            "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
            Some("zero area"),
        ),
    ];
    for (what, obj, expected) in cases {
        let mesh = write(dir.path(), "part.obj", obj);
        match (load_urdf(&urdf), expected) {
            (Ok(_), None) => {}
            (Ok(_), Some(_)) => panic!("{what}: loaded"),
            (Err(e), None) => panic!("{what}: {e}"),
            (Err(e), Some(word)) => {
                let err = e.to_string();
                assert!(
                    err.contains(&mesh.display().to_string()) && err.contains(word),
                    "{what}: {err}"
                );
            }
        }
    }
}

#[test]
fn a_urdf_nested_twenty_thousand_deep_is_an_error_not_an_abort() {
    let dir = common::temp_dir("urdf-deep");
    let deep = format!(
        r#"<robot name="r"><link name="a">{}{}</link></robot>"#,
        "<visual>".repeat(20_000),
        "</visual>".repeat(20_000)
    );
    let path = write(dir.path(), "deep.urdf", &deep);
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(
        err.contains(&path.display().to_string()) && err.contains("levels deep"),
        "{err}"
    );
}

#[test]
fn an_object_without_geometry_is_a_placement_error_not_a_panic() {
    let dir = common::temp_dir("urdf-empty-object");
    let object = dir.path().join("Ghost");
    std::fs::create_dir_all(&object).unwrap();
    write(
        &object,
        "model.urdf",
        r#"<robot name="Ghost"><link name="body"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link></robot>"#,
    );
    let set = ObjectSet::open(dir.path()).unwrap();
    let names = vec!["Ghost".to_string()];
    let err = match StaticScene::build(&common::assets(), &set, &names, 0) {
        Ok(_) => panic!("placed an object without geometry"),
        Err(e) => e,
    };
    let text = err.to_string();
    assert!(
        matches!(err, SetupError::Placement(_))
            && text.contains("Ghost")
            && text.contains("no usable geometry"),
        "{text}"
    );
}
