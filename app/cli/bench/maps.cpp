// synergy bench maps: training the SVR phase maps, and the speed and error of their evaluators.
#include <algorithm>
#include <cstdio>

#include "../common_options.h"
#include "../resources.h"
#include "bench.h"
#include "drive/oscillator.h"

namespace synergy::cli {

namespace {

int bench_maps(const Args& args) {
  const std::string path = args.value("--model", default_model_path());
  if (args.integer("--table-phases") % 256 != 0) throw UsageError("--table-phases: expected a multiple of 256");
  const Model m = load_model(path);
  const std::string style = args.value("--style");
  const int s = m.find_style(style);
  if (s < 0) throw UsageError("no style '" + style + "' in " + path);
  const VdpParams osc{2.0, 1.0, omega0_for_period(1.0 / m.styles[s].frequency_hz, 2.0, 1.0)};
  if (!args.flag("--json")) print_machine();
  auto t0 = std::chrono::steady_clock::now();
  std::vector<PhaseMaps> maps;
  double worst = 0;
  PhaseMapOptions options;
  options.table_phases = args.integer("--table-phases");
  options.table_radii = args.integer("--table-radii");
  for (int j = 0; j < m.source_count(); ++j) maps.emplace_back(m.sources.col(j), m.delays.col(j), osc, options);
  const double train_s = seconds_since(t0);
  for (const auto& p : maps) worst = std::max(worst, p.residual_rms().maxCoeff());
  // The tabulated evaluator against the kernel one, every source, in and beyond the annulus.
  TableError table;
  std::size_t table_bytes = 0;
  for (const auto& p : maps) {
    const TableError e = p.table_error();
    table.annulus = std::max(table.annulus, e.annulus);
    table.beyond = std::max(table.beyond, e.beyond);
    table.inputs += e.inputs;
    table_bytes += p.table_bytes();
  }
  const EvaluatorTiming timing = time_evaluators(maps.front(), "bench maps");
  const PhaseMaps& p = maps.front();
  const double speedup = timing.speedup();
  if (args.flag("--json")) {
    print_json({{"bench", "maps"},
                {"maps", m.source_count() * m.signal_count()},
                {"train_seconds", train_s},
                {"worst_residual", worst},
                {"fast_us_per_oscillator", timing.fast_us},
                {"libsvm_us_per_oscillator", timing.libsvm_us},
                {"fast_vs_libsvm_speedup", speedup},
                {"table_us_per_oscillator", timing.table_us},
                {"table_vs_libsvm_speedup", timing.table_speedup()},
                {"table_error_annulus", table.annulus},
                {"table_error_beyond", table.beyond},
                {"table_error_inputs", table.inputs},
                {"table_bytes", table_bytes}},
               2);
    return 0;
  }
  std::printf("train:    %d maps (%d sources x %d signals) in %.3f s, worst residual %.4f of the source SD\n",
              m.source_count() * m.signal_count(), m.source_count(), m.signal_count(), train_s, worst);
  std::printf("evaluate: all %d maps of one oscillator: shared kernels %.1f us, svm_predict per map %.1f us: %.1fx\n",
              p.signal_count(), timing.fast_us, timing.libsvm_us, speedup);
  std::printf("table:    %.3f us (%.0fx svm_predict, %.1fx shared kernels), %zu bytes for %d sources;\n"
              "          max error vs shared kernels %.2e of the source SD in the annulus, %.2e beyond it"
              " (%d inputs each)\n",
              timing.table_us, timing.table_speedup(), timing.fast_us / timing.table_us, table_bytes,
              m.source_count(), table.annulus, table.beyond, table.inputs);
  return 0;
}

}  // namespace

const Command& maps_benchmark() {
  const PhaseMapOptions o;
  static const Command c{
      .name = "maps",
      .summary = "SVR map training, and the speed and error of the evaluators",
      .about = "Time of training the SVR phase-space maps of all sources of a model (style NAME), their worst "
               "residual, and the speed of the shared-kernel evaluator against calling libsvm's svm_predict once per "
               "map; the tabulated evaluator the crowds use (P directions, R relative radii across the annulus): "
               "its speed and its largest error against the kernel evaluator, relative to the source SD, inside the "
               "annulus and beyond it.",
      .options = {model_option(), text("--style", "NAME", "normal", "Style whose maps are trained"),
                  integer("--table-phases", "P", 256, 8192, o.table_phases, "Directions of the table, a multiple of 256"),
                  integer("--table-radii", "R", 2, 16, o.table_radii, "Relative radii of the table"), json_option()},
      .run = bench_maps};
  return c;
}

}  // namespace synergy::cli
