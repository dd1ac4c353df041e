//! Malformed URDF, unknown geometry, missing mesh and missing texture give errors naming the file; no panic.

use crate::common;

use pickmap::scene::ObjectSet;
use pickmap::scene::urdf::load_urdf;

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const LINK_WITH: &str = r#"<robot name="r"><link name="body"><visual><geometry>GEOMETRY</geometry></visual></link></robot>"#;

#[test]
fn malformed_xml_names_the_file() {
    let dir = common::temp_dir("bad-xml");
    let path = write(
        dir.path(),
        "broken.urdf",
        r#"<robot name="r"><link name="a">"#,
    );
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(err.contains(&path.display().to_string()), "{err}");
    assert!(err.to_lowercase().contains("malformed"), "{err}");
}

#[test]
fn unknown_geometry_names_the_file_link_and_element() {
    let dir = common::temp_dir("bad-geometry");
    let path = write(
        dir.path(),
        "cone.urdf",
        &LINK_WITH.replace("GEOMETRY", r#"<cone radius="1"/>"#),
    );
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(
        err.contains(&path.display().to_string()) && err.contains("cone") && err.contains("body"),
        "{err}"
    );
}

#[test]
fn missing_mesh_names_the_mesh_path() {
    let dir = common::temp_dir("missing-mesh");
    let path = write(
        dir.path(),
        "m.urdf",
        &LINK_WITH.replace("GEOMETRY", r#"<mesh filename="meshes/nope.obj"/>"#),
    );
    let err = load_urdf(&path).unwrap_err().to_string();
    let mesh = dir.path().join("meshes/nope.obj");
    assert!(err.contains(&mesh.display().to_string()), "{err}");
    assert!(err.contains(&path.display().to_string()), "{err}");
}

#[test]
fn missing_texture_names_the_texture_path() {
    let dir = common::temp_dir("missing-texture");
    write(
        dir.path(),
        "t.mtl",
        "newmtl skin\nKd 1 1 1\nmap_Kd gone.png\n",
    );
    write(
        dir.path(),
        "t.obj",
        "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl skin\nf 1/1 2/2 3/3\n",
    );
    let path = write(
        dir.path(),
        "t.urdf",
        &LINK_WITH.replace("GEOMETRY", r#"<mesh filename="t.obj"/>"#),
    );
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(
        err.contains(&dir.path().join("gone.png").display().to_string()),
        "{err}"
    );
}

#[test]
fn missing_urdf_texture_and_corrupt_png_are_errors() {
    let dir = common::temp_dir("urdf-texture");
    let urdf = r#"<robot name="r"><link name="body"><visual><geometry><box size="1 1 1"/></geometry>
        <material name="m"><texture filename="skin.png"/></material></visual></link></robot>"#;
    let path = write(dir.path(), "tex.urdf", urdf);
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(
        err.contains(&dir.path().join("skin.png").display().to_string()),
        "{err}"
    );
    write(dir.path(), "skin.png", "not a png");
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(err.contains("skin.png") && err.contains("decode"), "{err}");
}

#[test]
fn bad_joint_structure_and_empty_object_set_are_errors() {
    let dir = common::temp_dir("structure");
    let urdf = r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>"#;
    let path = write(dir.path(), "j.urdf", urdf);
    let err = load_urdf(&path).unwrap_err().to_string();
    assert!(
        err.contains("ghost") && err.contains(&path.display().to_string()),
        "{err}"
    );
    let empty = common::temp_dir("empty-set");
    let err = ObjectSet::open(empty.path()).unwrap_err().to_string();
    assert!(err.contains(&empty.path().display().to_string()), "{err}");
}
