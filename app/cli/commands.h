// The synergy subcommands, one file each; main.cpp lists them in this order.
#pragma once

#include "command.h"

namespace synergy::cli {

const Command& info_command();
const Command& learn_command();
const Command& compare_command();
const Command& export_csv_command();
const Command& evaluate_command();
const Command& simulate_command();
const Command& synthesize_command();
const Command& render_command();  // cmd_render.cpp: built into both synergy and synergy-render
const Command& bench_command();   // bench/bench.cpp: one file per benchmark under bench/

}  // namespace synergy::cli
