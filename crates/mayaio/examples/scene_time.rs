fn main() {
    let name = std::env::args().nth(1).unwrap();
    let t = std::time::Instant::now();
    let opts = mayaio::ascii::scene::LoadOptions {
        read: mayaio::ascii::ReadOptions {
            lenient: false,
            threads: std::env::args().nth(2).map_or(1, |s| s.parse().unwrap()),
        },
        ..Default::default()
    };
    let s =
        mayaio::ascii::scene::Scene::read_with(&mayaio::io::Opener::new(), &name, &opts).unwrap();
    let load = t.elapsed();
    eprintln!(
        "load {:?} nodes {} conns {} problems {}",
        load,
        s.node_count(),
        s.own_connection_count(),
        s.problems().len()
    );
    let t = std::time::Instant::now();
    let roots = s.roots().len();
    eprintln!("derive {:?} roots {}", t.elapsed(), roots);
}
