//! `mayaio convert scene.mb scene.ma` (Maya binary to Maya ASCII) and `mayaio convert
//! scene.ma scene.mb` (the other way) through the library.

use mayaio::scene::report::SetMbReport;

use crate::common::{print_json, write_output, CmdResult, Ctx, Failure};

/// True when `convert` is asked for a scene conversion (a `.ma` output).
pub fn wants_scene(output: &str, format: Option<&str>) -> bool {
    format == Some("ma") || output.ends_with(".ma")
}

/// True when `convert` is asked for a Maya binary scene (a `.mb` output, or `.mb.gz`:
/// the output gzips it).
pub fn wants_mb(output: &str, format: Option<&str>) -> bool {
    format == Some("mb") || output.ends_with(".mb") || output.ends_with(".mb.gz")
}

/// `mayaio convert scene.ma scene.mb`: the library's one `.ma` -> `.mb` function
/// ([`mayaio::scene::mb::write::convert`], atomic); what could not be written is listed on
/// standard error (or in the JSON report) and makes the exit status 1.
pub fn ma_to_mb(ctx: &Ctx, input: &str, output: &str, json: bool) -> CmdResult {
    if json && output == "-" {
        return Err(Failure::Usage(
            "--json prints a report on stdout: write the .mb to a file".into(),
        ));
    }
    let report = mayaio::scene::mb::write::convert(&ctx.opener, input, output)?;
    if json {
        print_json(&report)?;
    } else {
        for line in report.lines() {
            eprintln!("mayaio: warning: {input}: {line}");
        }
        for note in &report.notes {
            eprintln!("mayaio: note: {input}: {note}");
        }
    }
    if report.is_complete() {
        Ok(())
    } else {
        Err(Failure::Reported)
    }
}

/// Converts an `.mb` (or `.mb.gz`) to `.ma` through the library's one function
/// ([`mayaio::binary::convert_file`], atomic); what could not be written is listed on
/// standard error (or in the JSON report) and makes the exit status 1.
pub fn mb_to_ma(ctx: &Ctx, input: &str, output: &str, json: bool) -> CmdResult {
    if json && output == "-" {
        return Err(Failure::Usage(
            "--json prints a report on stdout: write the .ma to a file".into(),
        ));
    }
    let report = mayaio::binary::convert_file(&ctx.opener, input, output)?;
    if json {
        print_json(&report)?;
    } else {
        for (what, n) in &report.skipped {
            eprintln!("mayaio: warning: {input}: {n} x {what} not written to {output}");
        }
    }
    if report.is_complete() {
        Ok(())
    } else {
        Err(Failure::Reported)
    }
}

/// True when `file` holds a Maya binary scene (by its first bytes).
pub fn is_mb_file(ctx: &Ctx, file: &str) -> Result<bool, Failure> {
    let data = ctx.opener.read(file)?;
    Ok(mayaio::binary::is_mb(&data))
}

/// `mayaio set` on a `.mb`: the value the scene model typed (`written`, the statements of
/// the `.ma` form the edit wrote) is encoded in the attribute's chunk; every other byte of
/// the file is kept, group sizes above the chunk fixed.
pub fn set_mb(
    ctx: &Ctx,
    input: &str,
    output: &str,
    node_path: &str,
    written: &[mayaio::ascii::value::SetAttr],
    json: bool,
) -> CmdResult {
    let data = ctx.opener.read(input)?;
    let (bytes, added) = mayaio::binary::layer::plan_set(&data, node_path, written)
        .map_err(|e| e.with_source(input))?;
    let Some(set) = written.iter().rev().find(|s| s.value.is_some()) else {
        return Err(Failure::Usage("no value to set".into()));
    };
    let plug = set.plug.attribute_path();
    let value_type = set.value.as_ref().map(|v| v.type_name().to_string());
    write_output(ctx, output, &bytes)?;
    if json {
        print_json(&SetMbReport {
            input: input.to_string(),
            output: output.to_string(),
            node: node_path.to_string(),
            attribute: plug,
            value_type,
            added_chunk: added,
            size_change: bytes.len() as i64 - data.len() as i64,
        })?;
    }
    Ok(())
}
