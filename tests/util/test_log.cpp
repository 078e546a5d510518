#include <catch2/catch.hpp>

#include "util/error.hpp"
#include "util/log.hpp"

TEST_CASE("errors carry the exit code of their class", "[util]") {
  CHECK(rfcorr::InputError("a.off", "line 3", "bad").code() == rfcorr::ExitCode::kBadInput);
  CHECK(std::string(rfcorr::InputError("a.off", "line 3", "bad").what()) == "a.off: line 3: bad");
  CHECK(rfcorr::IoError("x").code() == rfcorr::ExitCode::kIo);
  CHECK(rfcorr::NumericalError("x").code() == rfcorr::ExitCode::kNumerical);
  CHECK(rfcorr::UsageError("x").code() == rfcorr::ExitCode::kUsage);
}
