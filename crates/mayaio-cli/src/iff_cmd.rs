use crate::common::{CmdResult, Ctx};
use clap::Subcommand;
#[derive(Subcommand, Debug)]
pub enum IffCommand {
    Tree { file: String },
}
pub fn run(_ctx: &Ctx, _cmd: IffCommand) -> CmdResult {
    Ok(())
}
