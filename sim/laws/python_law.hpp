#pragma once
/// A control law written in Python (`controller.type: python`): the class named by the
/// scenario's `controller.python`, run in a Python process of its own for each run, so that a
/// study's runs go on every core at once, each as deterministic as the law is, and a law that
/// crashes or hangs fails its run, not the study. The process is the interpreter running
/// law_host.py (compiled in), over a socket; the contract is docs/python_laws.md's.

#include <memory>

#include "controller/control_law.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// Starts the law's process, imports its module and makes its class with the params (waiting
/// at most spec.timeout_s). Throws ControlLawError with the traceback's last line when it
/// cannot.
std::unique_ptr<ControlLaw> MakePythonLaw(const PythonLawSpec& spec);

}  // namespace twistbench
