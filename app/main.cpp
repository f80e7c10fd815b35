// bdem: static elastic analysis of 2D bonded particle models (Zhao et al. 2018).
#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "app/process.hpp"
#include "io/CaseFile.hpp"

int main(int argc, char** argv) {
  bdem::use_huge_pages(argv);
  CLI::App app{
      "bdem - implicit static solver for 2D bonded discrete element models\n"
      "(Zhao et al., Int J Numer Anal Methods Geomech 2018). Run `bdem static CASE.toml`."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "bdem 0.1.0");

  bdem::app::StaticArgs s;
  auto* st = app.add_subcommand("static", "Solve a case's static elastic state in one linear solve "
                                          "and report nu, E (Eq. 29-32)");
  st->add_option("case", s.case_file, "TOML case file (see cases/ucs_t20.toml)")->required();
  st->add_option("--set", s.overrides,
                 "Override a case key, e.g. --set bonds.ks_ratio=0.2 (repeatable; TOML values, a "
                 "bare word is a string)");
  st->add_option("--out", s.out_dir,
                 "Output folder for summary.json, result.h5, result.xdmf "
                 "(default out/<case name>)");
  st->footer("Case file keys:\n" + bdem::case_keys_help() +
             "\nExit status: 0 solved; 2 bad case file or option; 3 model cannot be solved "
             "(mechanism); 1 other failure.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (st->parsed()) return bdem::app::run_static(s);
  return 0;
}
