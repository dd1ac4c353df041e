use pickmap::camera::Camera;
use pickmap::render::{Gpu, Renderer};
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::task::{Task, TaskStatus};
use pickmap::sim::Sim;

#[test]
#[ignore]
fn scratch() {
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let set = ObjectSet::open(&assets.join("objects")).unwrap();
    let name = std::env::var("OBJ").unwrap_or("YcbHammer".into());
    let seed: u64 = std::env::var("SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut sim = Sim::new(Workcell::load(&assets).unwrap(), vec![set.load(&name).unwrap()]).unwrap();
    sim.reset(seed, &[name.clone()]).unwrap();
    let cam = Camera::homework_top_down();
    let mut r = Renderer::new(Gpu::headless().unwrap());
    let obs = r.observe(&sim.snapshot(false), &cam).unwrap();
    let c = pickmap::oracle::candidates(&obs, &cam, 1)[0];
    let d = obs.depth_at(c.grasp.x as i64, c.grasp.y as i64).unwrap();
    let wg = cam.image_grasp_to_world(&c.grasp, d as f64).unwrap();
    println!("cand {:?} width {}", c.grasp, c.width_m);
    let mut task = Task::grasp(&sim, &wg).unwrap();
    let mut n = 0;
    loop {
        let st = task.step(&mut sim);
        n += 1;
        if let TaskStatus::Running(p) = &st {
            if (format!("{p:?}") == "Close" || format!("{p:?}") == "Lift") && n % 6 == 0 {
                let o = &sim.objects()[0];
                println!("{p:?} step {n} opening {:.4} speed {:.4} obj z {:.4}\n{}", sim.gripper_opening_m(), sim.gripper_speed_m_s(), sim.object_position(o).z, sim.finger_contact_report());
            }
        }
        if let TaskStatus::Finished(r) = st { println!("{r:?}"); break; }
    }
}
