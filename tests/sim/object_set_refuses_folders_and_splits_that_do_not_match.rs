//! An object set whose split.csv lists a folder without model.urdf is an error (mask ids would
//! shift silently); a set without split.csv whose objects are not the homework's says so when a
//! split is asked for, instead of handing on names it does not hold.

use crate::common;

use pickmap::scene::ObjectSet;
use pickmap::scene::object_set::Split;

fn object(dir: &std::path::Path, name: &str) {
    let folder = dir.join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(
        common::assets().join("objects/YcbFoamBrick/model.urdf"),
        folder.join("model.urdf"),
    )
    .unwrap();
}

#[test]
fn a_listed_folder_without_model_urdf_is_an_error() {
    let dir = common::temp_dir("set-missing-urdf");
    object(dir.path(), "Brick");
    std::fs::create_dir_all(dir.path().join("Empty")).unwrap();
    // Not listed: a warning only, the set still opens.
    let set = ObjectSet::open(dir.path()).unwrap();
    assert_eq!(set.names, ["Brick"]);
    std::fs::write(
        dir.path().join("split.csv"),
        "name,split\nBrick,train\nEmpty,test\n",
    )
    .unwrap();
    let err = ObjectSet::open(dir.path()).unwrap_err().to_string();
    assert!(
        err.contains("'Empty'") && err.contains("split.csv") && err.contains("no model.urdf"),
        "{err}"
    );
}

#[test]
fn a_split_naming_objects_the_set_lacks_is_an_error() {
    let dir = common::temp_dir("set-no-split");
    object(dir.path(), "Brick");
    object(dir.path(), "Other");
    let set = ObjectSet::open(dir.path()).unwrap();
    let err = set.names_in(Split::Train).unwrap_err().to_string();
    assert!(
        err.contains("YcbHammer") && err.contains("no split.csv") && err.contains("Brick, Other"),
        "{err}"
    );
    std::fs::write(dir.path().join("split.csv"), "Brick,train\nOther,test\n").unwrap();
    let set = ObjectSet::open(dir.path()).unwrap();
    assert_eq!(set.names_in(Split::Train).unwrap(), ["Brick"]);
    assert_eq!(set.names_in(Split::Test).unwrap(), ["Other"]);
}
