#pragma once
// What every command shares: one error policy (exit statuses) and the optional plotting step.
#include <exception>
#include <iostream>
#include <string>

#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "solvers/StaticSolve.hpp"

namespace bdem::app {

// One error policy for every command: bad input 2, unsolvable model 3, anything else 1.
template <class F>
int guarded(const std::string& case_file, F&& body) {
  try {
    return body();
  } catch (const CaseError& e) {
    std::cerr << "bdem: error in case: " << e.what() << "\n";
    return 2;
  } catch (const UnstableTimeStep& e) {
    std::cerr << "bdem: error in case " << case_file << ": " << e.what() << "\n";
    return 2;
  } catch (const ModelError& e) {
    std::cerr << "bdem: cannot solve " << case_file << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "bdem: " << e.what() << "\n";
    return 1;
  }
}

/// Runs a plotting script on a result (a folder or a table); plots are optional, so a failure is
/// reported, not fatal. `what` names what is complete without them.
void plot(const std::string& script, const std::string& target, const std::string& what);

} // namespace bdem::app
