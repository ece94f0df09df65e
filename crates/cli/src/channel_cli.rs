//! The channel fuse's solver commands as text: `fold --channel-length L/d
//! --channel-width W/d [--side-walls ...]` (softfuse-app runs it) and `table --channel`
//! (the table in shards). No physics.

use crate::Failure;
use softfuse_app::channel::fold::ChannelFoldOutput;
use softfuse_solver::channel::ChannelMeshSpec;
use std::fmt::Write as _;

/// The channel fold as text.
pub(crate) fn fold_text(doc: &ChannelFoldOutput, timing: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "channel fuse L/d = {}, W/d = {}, {} side walls{} (Q_c = C_ch G b^4 W/(12 mu d^2))",
        doc.channel_length,
        doc.channel_width,
        doc.side_walls,
        if doc.compressibility == 0.0 {
            String::new()
        } else {
            format!(", slab G/K = {:.4e}", doc.compressibility)
        }
    );
    for r in &doc.meshes {
        let p = &r.point;
        let what = r.outcome_text("Lambda_c");
        let _ = write!(
            s,
            "  mesh {:<8} {what}; bulge {:.4} b at x = {:.4}, y = {:.4} (from the centre plane); gap at the side wall {:.4} b; {} unknowns, {} surface nodes",
            r.mesh, p.bulge_height, p.bulge_x, p.bulge_y, p.wall_gap, r.unknowns, r.surface_nodes
        );
        if timing {
            let _ = write!(s, "; {:.2} s", r.seconds);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "{}", doc.verdict);
    s
}

/// `softfuse table --channel [--shard i/n | --merge FILES]`.
pub(crate) fn table(args: &crate::args::TableArgs) -> Result<(), Failure> {
    use softfuse_table::channel::{ChannelRun, Shard, merge, write_merged};
    let failed = |e: softfuse_table::TableRunError| Failure::Output(e.into());
    if !args.merge.is_empty() {
        let rows = merge(&args.merge).map_err(failed)?;
        let path = write_merged(&args.out, &rows).map_err(failed)?;
        if !args.quiet {
            eprintln!("{} rows merged into {}", rows.len(), path.display());
        }
        return Ok(());
    }
    let mesh = ChannelMeshSpec::parse(args.mesh.trim())?;
    let shard = match args.shard.as_deref() {
        None => Shard::WHOLE,
        Some(text) => Shard::parse(text).map_err(Failure::Input)?,
    };
    let quiet = args.quiet;
    let progress = crate::table_progress(quiet);
    let run = ChannelRun::new(mesh, shard);
    let tables = run.run(progress).map_err(failed)?;
    let paths = tables.write(&args.out, shard).map_err(failed)?;
    if !quiet {
        for p in paths {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}
