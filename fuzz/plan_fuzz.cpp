// The Plan(...) syntax of plan requests, as typed by operators and sent to the planner.
#include <jig/plan/plan_request.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    jig::plan::ParsePlanSteps(text);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
