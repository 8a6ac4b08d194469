#include "sim/laws/plugin_law.hpp"

#include <dlfcn.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string_view>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

namespace twistbench {

namespace {

static_assert(std::is_standard_layout_v<twistbench_law_input> &&
                  sizeof(twistbench_law_input) == 27 * sizeof(double),
              "the law's input is 27 doubles, in law_host.py's order too");

constexpr std::size_t kErrorSize = 512;

[[noreturn]] void Fail(const std::string& why) { throw ControlLawError(why); }

class PluginLaw final : public ControlLaw {
 public:
  PluginLaw(const twistbench_law_plugin* table, const PluginLawSpec& spec) : table_(table) {
    std::array<char, kErrorSize> error;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    error[0] = '\0';
    law_ = table_->create(spec.params_json.c_str(), error.data(), error.size());
    if (law_ == nullptr) {
      Fail(fmt::format("controller.plugin: {} cannot be made: {}", table_->name, error.data()));
    }
  }
  PluginLaw(const PluginLaw&) = delete;
  PluginLaw& operator=(const PluginLaw&) = delete;
  ~PluginLaw() override { table_->destroy(law_); }

  LawOutputKind output_kind() const override {
    return table_->output_kind == 1 ? LawOutputKind::kCommand : LawOutputKind::kU1;
  }

  LawOutput Evaluate(const LawInput& in) override {
    const twistbench_law_input x = FlatLawInput(in);
    twistbench_law_output out{};
    std::array<char, kErrorSize> error;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    error[0] = '\0';
    if (table_->update(law_, &x, &out, error.data(), error.size()) != 0) {
      Fail(fmt::format("controller.plugin: {}: {}", table_->name, error.data()));
    }
    for (const double v : {out.value[0], out.value[1], out.sigma[0], out.sigma[1]}) {
      if (!std::isfinite(v)) {
        Fail(
            fmt::format("controller.plugin: {} returned a value that is not finite ({}, {}; "
                        "sigma {}, {})",
                        table_->name, out.value[0], out.value[1], out.sigma[0], out.sigma[1]));
      }
    }
    return LawOutput{.value = {out.value[0], out.value[1]}, .sigma = {out.sigma[0], out.sigma[1]}};
  }

  void Commit(const LawInput& in) override {
    const twistbench_law_input x = FlatLawInput(in);
    std::array<char, kErrorSize> error;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    error[0] = '\0';
    if (table_->advance(law_, &x, error.data(), error.size()) != 0) {
      Fail(fmt::format("controller.plugin: {}: {}", table_->name, error.data()));
    }
  }

  void Reset() override {
    Fail("controller.plugin: a plugin's law is made new for each run and cannot be reset");
  }

 private:
  const twistbench_law_plugin* table_;
  void* law_ = nullptr;
};

}  // namespace

twistbench_law_input FlatLawInput(const LawInput& in) {
  const TrackingError& e = *in.error;
  return twistbench_law_input{
      .t_s = in.t_s,
      .period_s = in.period_s,
      .e = {e.e(0), e.e(1)},
      .s = {in.s[0], in.s[1]},
      .integral = {in.integral[0], in.integral[1]},
      .ke = {in.ke[0], in.ke[1]},
      .d_m = in.d_m,
      .Lh_m = e.Lh_m,
      .phi_rad = e.phi_rad,
      .gamma_rad = e.gamma_rad,
      .theta_e_rad = e.theta_e_rad,
      .A = {e.A(0), e.A(1)},
      .robot = {in.robot.x_m, in.robot.y_m, in.robot.theta_rad},
      .reference = {in.reference.pose.x_m, in.reference.pose.y_m, in.reference.pose.theta_rad,
                    in.reference.v_mps, in.reference.w_radps},
      .command = {in.last_command.v_mps, in.last_command.w_radps}};
}

std::vector<std::filesystem::path> LawPluginSearchPath() {
  std::vector<std::filesystem::path> folders;
  if (const char* env = std::getenv("TWISTBENCH_PLUGIN_PATH")) {
    std::string_view rest = env;
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view folder = rest.substr(0, colon);
      if (!folder.empty()) folders.emplace_back(folder);
      rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    }
  }
  // the binary this function is in: the CLI, a test, or the Python module
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&LawPluginSearchPath), &info) != 0 &&  // NOLINT
      info.dli_fname != nullptr) {
    std::error_code ec;
    const std::filesystem::path binary = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) {
      folders.push_back(binary.parent_path().parent_path() / TWISTBENCH_LAW_PLUGIN_DIR);
    }
  }
  return folders;
}

std::optional<std::filesystem::path> FindLawPlugin(const std::string& name) {
  for (const std::filesystem::path& folder : LawPluginSearchPath()) {
    std::error_code ec;
    const std::filesystem::path file = folder / (name + ".so");
    if (std::filesystem::is_regular_file(file, ec)) {
      return std::filesystem::absolute(file).lexically_normal();  // dlopen's: with a /
    }
  }
  return std::nullopt;
}

const twistbench_law_plugin* LoadLawPlugin(const std::filesystem::path& library, std::string& why) {
  // loaded once and never closed: a law's code must outlive every run that made one
  static std::mutex mutex;
  static std::map<std::filesystem::path, std::pair<const twistbench_law_plugin*, std::string>>
      loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto [at, fresh] = loaded.try_emplace(library);
  auto& [table, error] = at->second;
  if (fresh) {
    void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      error = fmt::format("cannot load it: {}", dlerror());
    } else {
      using Version = std::uint32_t (*)();
      using Table = const twistbench_law_plugin* (*)();
      const auto version =
          reinterpret_cast<Version>(dlsym(handle, "twistbench_law_abi_version"));       // NOLINT
      const auto get = reinterpret_cast<Table>(dlsym(handle, "twistbench_law_table"));  // NOLINT
      if (version == nullptr || get == nullptr) {
        error =
            "not a twistbench law plugin (it exports no twistbench_law_abi_version and "
            "twistbench_law_table: TWISTBENCH_LAW_PLUGIN writes them)";
      } else if (const std::uint32_t v = version(); v != TWISTBENCH_LAW_ABI_VERSION) {
        error = fmt::format(
            "built for the law ABI {}; this twistbench loads ABI {} (rebuild it "
            "against this twistbench's headers)",
            v, TWISTBENCH_LAW_ABI_VERSION);
      } else if (const twistbench_law_plugin* t = get();
                 t == nullptr || t->abi_version != TWISTBENCH_LAW_ABI_VERSION ||
                 t->input_size != sizeof(twistbench_law_input) || t->create == nullptr ||
                 t->update == nullptr || t->advance == nullptr || t->destroy == nullptr ||
                 t->name == nullptr || (t->output_kind != 0 && t->output_kind != 1)) {
        error =
            "its twistbench_law_table is not of this ABI (a null table, function or name, "
            "another input size, or an output_kind other than 0 and 1)";
      } else {
        table = t;
      }
    }
  }
  why = error;
  return table;
}

std::unique_ptr<ControlLaw> MakePluginLaw(const PluginLawSpec& spec) {
  std::string why;
  const twistbench_law_plugin* table = LoadLawPlugin(spec.library, why);
  if (table == nullptr)
    Fail(fmt::format("controller.plugin.library: {}: {}", spec.library.string(), why));
  return std::make_unique<PluginLaw>(table, spec);
}

}  // namespace twistbench
