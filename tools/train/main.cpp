// hil train: the tuner's two training stages (paper section 4), seeded and reproducible.
//
//   hil train                      offline stage: search target gains per condition, build the
//                                  dataset, train type-2 and type-1, write configs/tuners/*.json
//   hil train --report             then evaluate passive / fixed / type-1 / type-2 (+ online) on the
//                                  documented and held-out cases: docs/tuner-results.md, figures
//   hil train --report-only        evaluation with the existing weights files
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "hil/app/app.h"
#include "hil/control/gains.h"
#include "hil/fuzzy/weights_io.h"
#include "hil/run/run_csv.h"
#include "train.h"

namespace fs = std::filesystem;
using namespace hil;

namespace {

std::string num(double v, int prec = 3) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

std::string gains_text(const Gains& g) {
  return "(" + num(g.lambda1, 2) + ", " + num(g.lambda2, 2) + ", " + num(g.lambda3, 3) + ", " + num(g.lambda4, 2) +
         ", " + num(g.lambda5, 2) + ")";
}

struct Options {
  std::string root;
  std::uint64_t seed = fuzzy::kDefaultSeed;
  int levels = 3;
  int sample_every = 20;
  double recurrent_noise = 1.0;
  train::NetOptions net;
  double online_lr = 0.005;
  double online_max_step = 1e-3;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil train: offline (target gains per condition -> dataset -> type-2 / type-1 networks) "
               "and the evaluation report"};
  Options o;
#ifdef HIL_SOURCE_DIR
  o.root = HIL_SOURCE_DIR;
#endif
  bool report = false;
  bool report_only = false;
  std::string plot;
  std::string log_level = "info";
  cli.add_option("--root", o.root, "source tree (configs/tuners, docs/ are written under it)")->capture_default_str();
  cli.add_option("--seed", o.seed, "seed of initialisation, shuffling and recurrent noise")->capture_default_str();
  cli.add_option("--levels", o.levels, "coordinate-search refinement levels (factor 2, sqrt 2, ...)")
      ->capture_default_str();
  cli.add_option("--sample-every", o.sample_every, "dataset: one sample per N control steps")->capture_default_str();
  cli.add_option("--epochs", o.net.epochs, "Adam epochs")->capture_default_str();
  cli.add_option("--rules", o.net.rules, "fuzzy rules")->capture_default_str();
  cli.add_option("--online-lr", o.online_lr, "report: learning rate of the online rows")->capture_default_str();
  cli.add_option("--online-max-step", o.online_max_step, "report: max_step of the online rows")->capture_default_str();
  cli.add_flag("--report", report, "after training, evaluate and write docs/tuner-results.md and figures");
  cli.add_flag("--report-only", report_only, "evaluate the existing weights (no training)");
  cli.add_option("--plot", plot, "hil-plot executable for the figures (default: beside this binary)");
  cli.add_option("--log-level", log_level, app::kLogLevels);
  CLI11_PARSE(cli, argc, argv);
  o.net.seed = o.seed;

  try {
    app::setup_logging("train", log_level);
    const fs::path root(o.root);
    const fs::path tuners = root / "configs" / "tuners";
    fs::create_directories(tuners);
    const std::string w2 = (tuners / "type2_default.json").string();
    const std::string w1 = (tuners / "type1_default.json").string();
    const auto ranges = train::tuner_ranges();
    nlohmann::json meta;
    std::ostringstream training_md;

    if (!report_only) {
      // ---- 1. target gains per condition
      const auto conds = train::training_conditions();
      std::vector<Gains> targets;
      training_md << "| condition | cost at recommended | cost at target | target λ1..λ5 | runs |\n|---|---|---|---|---|\n";
      for (const auto& c : conds) {
        const auto r = train::search_gains(c, ranges, o.levels);
        spdlog::info("{}: cost {:.4f} -> {:.4f} in {} runs, gains {}", c.name, r.start_cost, r.cost, r.evaluations,
                     gains_text(r.gains));
        training_md << "| " << c.name << " | " << num(r.start_cost) << " | " << num(r.cost) << " | "
                    << gains_text(r.gains) << " | " << r.evaluations << " |\n";
        targets.push_back(r.gains);
      }
      // ---- 2. dataset
      const auto data = train::build_dataset(conds, targets, ranges, o.sample_every, o.recurrent_noise, o.seed);
      spdlog::info("dataset: {} samples", data.inputs.cols());
      // ---- 3. networks
      for (const auto type : {fuzzy::FuzzyType::type2, fuzzy::FuzzyType::type1}) {
        std::vector<double> loss;
        auto tuner = train::train_network(data, type, o.net, &loss);
        const std::string path = type == fuzzy::FuzzyType::type2 ? w2 : w1;
        tuner.save(path);
        spdlog::info("{}: mse {:.4f} -> {:.4f}, wrote {}", fuzzy::to_string(type), loss.front(), loss.back(), path);
        training_md << "\n" << fuzzy::to_string(type) << ": training MSE (network output units) " << num(loss.front(), 4)
                    << " → " << num(loss.back(), 4) << " over " << o.net.epochs << " epochs.\n";
      }
      training_md << "\nDataset: " << data.inputs.cols() << " samples (one per " << o.sample_every
                  << " control steps along each condition's run with its target gains).\n";
      std::ofstream(root / "tests" / "train" / "data" / "training_summary.md") << training_md.str();
    }
    if (!(report || report_only)) return 0;

    // ---- evaluation
    struct Row {
      std::string label;
      train::Controller ctl;
    };
    train::Controller passive;
    passive.mode = config::ControllerMode::passive;
    train::Controller paper;
    paper.preset = "paper";
    train::Controller rec;
    train::Controller t1;
    t1.mode = config::ControllerMode::type1;
    t1.weights = w1;
    train::Controller t2 = t1;
    t2.mode = config::ControllerMode::type2;
    t2.weights = w2;
    train::Controller t2o = t2;
    t2o.online = true;
    t2o.learning_rate = o.online_lr;
    t2o.max_step = o.online_max_step;
    const std::vector<Row> rows = {{"passive", passive},         {"fixed (paper)", paper},
                                   {"fixed (recommended)", rec}, {"type-1 tuned", t1},
                                   {"type-2 tuned", t2},         {"type-2 tuned + online", t2o}};
    const fs::path out_dir = root / "build-train" / "train-runs";
    fs::create_directories(out_dir);
    const fs::path fig_dir = root / "docs" / "figures";
    fs::create_directories(fig_dir);
    if (plot.empty()) {
      std::error_code ec;
      const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
      if (!ec) plot = (exe.parent_path() / "hil-plot").string();
    }
    std::ostringstream md;
    std::ostringstream summary;
    summary << "| case | held out | passive | fixed paper | fixed rec. | type-1 | type-2 | type-2 + online | "
               "type-2 < type-1 | type-2 < best fixed |\n|---|---|---|---|---|---|---|---|---|---|\n";
    nlohmann::json ref = nlohmann::json::object();
    int claim[3] = {0, 0, 0};  // type-2 < type-1 < passive on RMS z_s, ż_s, z̈_s
    int t2_beats_t1 = 0, t2_beats_fixed = 0, ncases = 0, held_t2_t1 = 0, held_t2_fixed = 0, nheld = 0;
    for (const auto& ec : train::evaluation_cases()) {
      const auto& c = ec.condition;
      const std::string cname = train::make_scenario(c, rec).name;
      md << "\n### " << cname << (ec.held_out ? " (held out)" : "") << "\n\n";
      md << "| controller | RMS z_s [mm] | RMS ż_s [m/s] | RMS z̈_s [m/s²] | Wk RMS [m/s²] | max travel [mm] | "
            "force-limit time | cost J |\n|---|---|---|---|---|---|---|---|\n";
      std::vector<train::RunFigures> figs;
      const bool want_csv = cname == "bump" || cname == "paper_road1_printed" || cname == "iso_C_72" ||
                            cname == "paper_road2_step_filtered";
      std::vector<std::string> csvs;
      for (const auto& r : rows) {
        const auto sc = train::make_scenario(c, r.ctl);
        std::unique_ptr<run::RunCsvWriter> csv;
        const std::string csv_path =
            (out_dir / (cname + "_" + std::to_string(figs.size()) + ".csv")).string();
        if (want_csv && (r.label == "passive" || r.label == "type-1 tuned" || r.label == "type-2 tuned")) {
          csv = std::make_unique<run::RunCsvWriter>(csv_path);
          csvs.push_back(csv_path);
        }
        const auto f = train::run(sc, [&](const run::RunRow& row) {
          if (csv) csv->write(row);
        });
        if (csv) csv->close();
        figs.push_back(f);
        spdlog::info("{} / {}: Wk {:.3f}, z̈ {:.3f}, J {:.3f}", cname, r.label, f.rms_wk, f.rms_ddz_s, f.cost);
        md << "| " << r.label << " | " << num(1e3 * f.rms_z_s, 2) << " | " << num(f.rms_dz_s, 4) << " | "
           << num(f.rms_ddz_s) << " | " << num(f.rms_wk) << " | " << num(1e3 * f.max_travel, 1) << " | "
           << num(100.0 * f.limit_fraction, 1) << " % | " << num(f.cost) << " |\n";
        if (r.label.starts_with("type") && r.label.find("online") == std::string::npos && cname == "bump") {
          ref[r.label == "type-1 tuned" ? "type1_bump" : "type2_bump"] = {
              {"rms_z_s_m", f.rms_z_s}, {"rms_dz_s_mps", f.rms_dz_s}, {"rms_ddz_s_mps2", f.rms_ddz_s},
              {"rms_wk_mps2", f.rms_wk}};
        }
      }
      // Comparison on the cost J (lower is better); best fixed = min(paper, recommended).
      const double best_fixed = std::min(figs[1].cost, figs[2].cost);
      const bool a = figs[4].cost < figs[3].cost;
      {
        const double v[3][3] = {{figs[0].rms_z_s, figs[3].rms_z_s, figs[4].rms_z_s},
                                {figs[0].rms_dz_s, figs[3].rms_dz_s, figs[4].rms_dz_s},
                                {figs[0].rms_ddz_s, figs[3].rms_ddz_s, figs[4].rms_ddz_s}};
        for (int m = 0; m < 3; ++m) claim[m] += (v[m][2] < v[m][1] && v[m][1] < v[m][0]) ? 1 : 0;
      }
      const bool b = figs[4].cost < best_fixed;
      ++ncases;
      t2_beats_t1 += a;
      t2_beats_fixed += b;
      if (ec.held_out) {
        ++nheld;
        held_t2_t1 += a;
        held_t2_fixed += b;
      }
      summary << "| " << cname << " | " << (ec.held_out ? "yes" : "") << " | " << num(figs[0].cost) << " | "
              << num(figs[1].cost) << " | " << num(figs[2].cost) << " | " << num(figs[3].cost) << " | "
              << num(figs[4].cost) << " | " << num(figs[5].cost) << " | " << (a ? "yes" : "no") << " | "
              << (b ? "yes" : "no") << " |\n";
      if (!csvs.empty() && fs::exists(plot)) {
        const std::string cmd = "'" + plot + "' '" + csvs[0] + "' '" + csvs[1] + "' '" + csvs[2] +
                                "' --label passive --label type-1 --label type-2 --signals z_s,dz_s,ddz_s,i_sv --out '" +
                                fig_dir.string() + "' --prefix tuner_" + cname + "_ --title " + cname +
                                " --size 640x360 > /dev/null 2>&1";
        if (std::system(cmd.c_str()) != 0) spdlog::warn("hil-plot failed for {}", cname);
        else md << "\n![" << cname << " body acceleration](figures/tuner_" << cname << "_ddz_s.png)\n";
      }
    }
    std::ofstream(root / "tests" / "train" / "data" / "reference_metrics.json") << ref.dump(2) << "\n";

    std::ifstream ts(root / "tests" / "train" / "data" / "training_summary.md");
    std::stringstream tsb;
    tsb << ts.rdbuf();
    std::ofstream doc(root / "docs" / "tuner-results.md");
    doc << "# Tuner results (generated by `hil train --report`; do not edit)\n\n"
        << "Reproduce: `./build-train/bin/hil-train --report` (seed " << o.seed
        << ", single-threaded, bit-reproducible on the same hardware).\n\n"
        << "## Method\n\n"
        << "Cost of a run (lower is better): J = Wk-RMS(z̈_s) + 20·RMS(z_s)[m] + 50·max(0, max travel − 0.08 m) "
           "+ 2·(time at force limit / duration).\n\n"
        << "Offline stage: for each training condition a coordinate search in log λ1..λ3 (factors 2, √2, 2^¼; "
           "λ4, λ5, ε, φ at the recommended set) from the recommended gains finds the condition's fixed-gain "
           "optimum; the run with those gains gives the tuner inputs u = (s, f_a − f_d, z̈_s) every "
        << o.sample_every
        << " steps and the targets gain_to_output(λ*). The recurrent inputs are the target plus Gaussian noise "
           "(σ = "
        << o.recurrent_noise
        << " output units) so the network cannot just copy its fed-back output. Type-2 and type-1 networks ("
        << o.net.rules << " rules, EIASC) are trained by Adam (lr " << o.net.learning_rate << ", batch "
        << o.net.batch << ", " << o.net.epochs
        << " epochs). Plant perturbations change the plant only; the controller keeps the nominal model.\n\n"
        << "Online stage (`controller.tuner.online: true`, rows \"+ online\": learning_rate " << o.online_lr
        << ", max_step " << o.online_max_step
        << "): one bounded step per tuner update on J_k = ½ z̈_s[k+1]², gradient from the force law "
           "(hil/fuzzy/tuner_stage.h).\n\n"
        << "ISO roads of the training use seeds 11-14; the evaluation uses seed 1. Held-out cases: m_s ±25 %, "
           "k_s ±20 % (training saw ±10 %), ISO class D at 72 km/h and class C at 54 km/h.\n\n"
        << "## Training conditions and target gains\n\n"
        << tsb.str() << "\n## Summary (cost J)\n\n"
        << summary.str() << "\n"
        << "type-2 < type-1 on " << t2_beats_t1 << "/" << ncases << " cases (held out: " << held_t2_t1 << "/"
        << nheld << "); type-2 < best fixed (paper, recommended) on " << t2_beats_fixed << "/" << ncases
        << " (held out: " << held_t2_fixed << "/" << nheld << ").\n\n"
        << "The paper's claim type-2 < type-1 < passive holds on RMS body displacement in " << claim[0] << "/"
        << ncases << " cases, on RMS body velocity in " << claim[1] << "/" << ncases
        << ", on RMS body acceleration in " << claim[2] << "/" << ncases << ".\n\n"
        << "The online rows use the myopic one-step cost ½ z̈_s[k+1]²: it is not the run cost J, and on the "
           "rough roads it tends to raise J (see the \"type-2 + online\" column); online learning is therefore "
           "off by default (controller.tuner.online: false).\n\n## Per case\n"
        << md.str();
    spdlog::info("wrote docs/tuner-results.md");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hil train: error:\n" << e.what() << "\n";
    return 2;
  }
}
