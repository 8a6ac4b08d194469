#pragma once
/// The ABI of a control law built out of tree (`controller.type: plugin`): a shared library,
/// loaded by twistbench at run time, that exports two C functions,
///
///   std::uint32_t twistbench_law_abi_version(void);           // TWISTBENCH_LAW_ABI_VERSION
///   const twistbench_law_plugin* twistbench_law_table(void);  // its table
///
/// and a plugin built against another version of this header is refused. This header is the
/// whole of what a plugin sees of twistbench: it includes no other twistbench header, so that
/// the ABI is these structs and nothing else. TWISTBENCH_LAW_PLUGIN(Class, "name") writes both
/// functions for a C++ class; the installed package's CMake function
/// twistbench_add_law_plugin(TARGET SOURCES...) builds one (docs/plugin_laws.md).
///
/// Bump TWISTBENCH_LAW_ABI_VERSION with any change to the structs or to what their members mean.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#define TWISTBENCH_LAW_ABI_VERSION 1u

extern "C" {

/// What a law is given each period (SI units, angles in radians, all at t_k): the members of
/// twistbench::LawInput, flattened.
struct twistbench_law_input {
  double t_s, period_s;
  double e[2];         ///< Lh_e, phi_e
  double s[2];         ///< eq. (14)
  double integral[2];  ///< the integral of e in s
  double ke[2];
  double d_m;
  double Lh_m, phi_rad, gamma_rad, theta_e_rad;  ///< eqs. (3)-(5)
  double A[2];                                   ///< eq. (9)
  double robot[3];                               ///< the feedback pose: x_m, y_m, theta_rad
  double reference[5];  ///< the virtual robot: x_m, y_m, theta_rad, v_mps, w_radps
  double command[2];    ///< the previous period's command after the limits: v_mps, w_radps
};

/// One period's answer: u1 (or v, w: `output_kind`) and the state the log shows as sigma.
struct twistbench_law_output {
  double value[2];
  double sigma[2];
};

/// A law's table. Each function that can fail returns nonzero (null for create) and writes a
/// message of at most error_size bytes, '\0' included, into `error`.
struct twistbench_law_plugin {
  std::uint32_t abi_version;  ///< TWISTBENCH_LAW_ABI_VERSION as the plugin was built
  std::uint32_t input_size;   ///< sizeof(twistbench_law_input) as the plugin was built
  const char* name;           ///< one word, for messages
  int output_kind;            ///< 0: u1 into eq. (11); 1: the command (v, w) itself
  /// A new law from its parameters (controller.plugin.params as a JSON object), or null.
  void* (*create)(const char* params_json, char* error, std::size_t error_size);
  /// The period's output and the state before it.
  int (*update)(void* law, const twistbench_law_input* in, twistbench_law_output* out, char* error,
                std::size_t error_size);
  /// After a period whose command no limit cut (anti-windup), with that period's input.
  int (*advance)(void* law, const twistbench_law_input* in, char* error, std::size_t error_size);
  void (*destroy)(void* law);
};

}  // extern "C"

namespace twistbench::plugin {

/// Whether a law gives u1 (into eq. 11) or the command itself.
enum class Output { kU1 = 0, kCommand = 1 };

inline void CopyError(const char* what, char* error, std::size_t size) {
  if (size == 0) return;
  std::strncpy(error, what, size - 1);
  error[size - 1] = '\0';
}

/// The table of a C++ law class `Law`:
///   explicit Law(const nlohmann::json& params);             // may throw
///   std::array<double, 2> Update(const twistbench_law_input&);  // may throw
///   void Advance(const twistbench_law_input&);              // optional
///   std::array<double, 2> Sigma() const;                    // optional (else zeros)
///   static constexpr Output kOutput = Output::kCommand;     // optional (else u1)
template <typename Law>
twistbench_law_plugin Table(const char* name) {
  twistbench_law_plugin table{};
  table.abi_version = TWISTBENCH_LAW_ABI_VERSION;
  table.input_size = sizeof(twistbench_law_input);
  table.name = name;
  if constexpr (requires { Law::kOutput; }) {
    table.output_kind = static_cast<int>(Law::kOutput);
  } else {
    table.output_kind = static_cast<int>(Output::kU1);
  }
  table.create = [](const char* params, char* error, std::size_t size) -> void* {
    try {
      return new Law(nlohmann::json::parse(params));
    } catch (const std::exception& e) {
      CopyError(e.what(), error, size);
      return nullptr;
    } catch (...) {  // nothing may cross the C boundary
      CopyError("an exception that is not a std::exception", error, size);
      return nullptr;
    }
  };
  table.update = [](void* law, const twistbench_law_input* in, twistbench_law_output* out,
                    char* error, std::size_t size) -> int {
    try {
      Law& l = *static_cast<Law*>(law);
      if constexpr (requires { l.Sigma(); }) {
        const std::array<double, 2> sigma = l.Sigma();
        out->sigma[0] = sigma[0];
        out->sigma[1] = sigma[1];
      } else {
        out->sigma[0] = out->sigma[1] = 0.0;
      }
      const std::array<double, 2> value = l.Update(*in);
      out->value[0] = value[0];
      out->value[1] = value[1];
      return 0;
    } catch (const std::exception& e) {
      CopyError(e.what(), error, size);
      return 1;
    } catch (...) {
      CopyError("an exception that is not a std::exception", error, size);
      return 1;
    }
  };
  table.advance = [](void* law, const twistbench_law_input* in, char* error,
                     std::size_t size) -> int {
    try {
      Law& l = *static_cast<Law*>(law);
      if constexpr (requires { l.Advance(*in); }) l.Advance(*in);
      return 0;
    } catch (const std::exception& e) {
      CopyError(e.what(), error, size);
      return 1;
    } catch (...) {
      CopyError("an exception that is not a std::exception", error, size);
      return 1;
    }
  };
  table.destroy = [](void* law) { delete static_cast<Law*>(law); };
  return table;
}

}  // namespace twistbench::plugin

/// The two exported functions of a plugin whose law is the C++ class `Law`, named `name`.
#define TWISTBENCH_LAW_PLUGIN(Law, name)                                                      \
  extern "C" __attribute__((visibility("default"))) std::uint32_t twistbench_law_abi_version( \
      void) {                                                                                 \
    return TWISTBENCH_LAW_ABI_VERSION;                                                        \
  }                                                                                           \
  extern "C" __attribute__((visibility("default"))) const twistbench_law_plugin*              \
  twistbench_law_table(void) {                                                                \
    static const twistbench_law_plugin table = twistbench::plugin::Table<Law>(name);          \
    return &table;                                                                            \
  }
