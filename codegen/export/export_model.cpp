// export_model: writes constexpr model headers.
//   export_model --test-models   [--root DIR]   tiny nets of tests/mlp/generated/
//   export_model --placeholders  [--root DIR]   placeholder models in firmware/models/
//   export_model --model FILE --out HEADER --struct NAME [--name NAME] [--command CMD]
//                [--description TEXT] [--inputs a,b,..] [--outputs a,b,..] [--prov key=value]...
//     exports a model saved with fmp::train::save_model.
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "export/exporter.hpp"
#include "export/presets.hpp"

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

int usage() {
  std::fprintf(stderr,
               "usage: export_model --test-models [--root DIR]\n"
               "       export_model --placeholders [--root DIR]\n"
               "       export_model --model FILE --out HEADER --struct NAME [--name NAME]\n"
               "                    [--command CMD] [--description TEXT] [--inputs a,b,..]\n"
               "                    [--outputs a,b,..] [--prov key=value]...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode, root = ".", model_path, out, command;
  fmp::codegen::ExportOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    try {
      if (a == "--test-models" || a == "--placeholders") mode = a;
      else if (a == "--root") root = next();
      else if (a == "--model") { mode = "--model"; model_path = next(); }
      else if (a == "--out") out = next();
      else if (a == "--struct") opt.struct_name = next();
      else if (a == "--name") opt.model_name = next();
      else if (a == "--command") command = next();
      else if (a == "--description") opt.description = next();
      else if (a == "--inputs") opt.input_names = split_commas(next());
      else if (a == "--outputs") opt.output_names = split_commas(next());
      else if (a == "--prov") {
        const std::string kv = next();
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("--prov needs key=value");
        opt.provenance.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      } else if (a == "-h" || a == "--help") return usage();
      else throw std::invalid_argument("unknown option " + a);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "export_model: %s\n", e.what());
      return usage();
    }
  }
  try {
    std::vector<fmp::codegen::GeneratedFile> files;
    if (mode == "--test-models") {
      files = fmp::codegen::make_test_models(
          "build/<dir>/bin/export_model --test-models --root .  (target export_model)",
          FMP_PROJECT_VERSION);
    } else if (mode == "--placeholders") {
      files = fmp::codegen::make_placeholder_models(
          "build/<dir>/bin/export_model --placeholders --root .  (target export_model)",
          FMP_PROJECT_VERSION);
    } else if (mode == "--model") {
      if (out.empty()) throw std::invalid_argument("--model needs --out");
      if (command.empty()) {
        command = "export_model";
        for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
      }
      opt.regenerate_command = command;
      const fmp::train::Model m = fmp::train::load_model(model_path);
      fmp::codegen::write_file(out, fmp::codegen::export_header(m, opt));
      std::fprintf(stderr, "wrote %s\n", out.c_str());
      return 0;
    } else {
      return usage();
    }
    for (const auto& f : files) {
      const std::string path = root + "/" + f.path;
      fmp::codegen::write_file(path, f.text);
      std::fprintf(stderr, "wrote %s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
