#include "database/records.h"

#include <array>
#include <string>

#include "database/database_error.h"

namespace exo {

namespace {

constexpr std::array<std::string_view, 4> kSexNames = {"unspecified", "female", "male", "other"};
constexpr std::array<std::string_view, 4> kSideNames = {"none", "left", "right", "both"};
constexpr std::array<std::string_view, 2> kModeNames = {"simulation", "hardware"};
constexpr std::array<std::string_view, 6> kStatusNames = {"planned", "running", "completed",
                                                          "aborted", "interrupted", "fell"};

template <typename E, std::size_t N>
E ParseName(const std::array<std::string_view, N>& names, std::string_view name, const char* what) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) {
      return static_cast<E>(i);
    }
  }
  throw DatabaseError("unknown " + std::string(what) + " '" + std::string(name) +
                      "' in the database");
}

}  // namespace

std::string_view SexName(Sex sex) { return kSexNames.at(static_cast<std::size_t>(sex)); }
std::string_view AffectedSideName(AffectedSide side) {
  return kSideNames.at(static_cast<std::size_t>(side));
}
std::string_view SessionModeName(SessionMode mode) {
  return kModeNames.at(static_cast<std::size_t>(mode));
}
std::string_view SessionStatusName(SessionStatus status) {
  return kStatusNames.at(static_cast<std::size_t>(status));
}

Sex ParseSex(std::string_view name) { return ParseName<Sex>(kSexNames, name, "sex"); }
AffectedSide ParseAffectedSide(std::string_view name) {
  return ParseName<AffectedSide>(kSideNames, name, "affected side");
}
SessionMode ParseSessionMode(std::string_view name) {
  return ParseName<SessionMode>(kModeNames, name, "session mode");
}
SessionStatus ParseSessionStatus(std::string_view name) {
  return ParseName<SessionStatus>(kStatusNames, name, "session status");
}

}  // namespace exo
