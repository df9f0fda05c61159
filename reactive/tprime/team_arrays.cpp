#include "reactive/tprime/team_arrays.h"

#include <cctype>

namespace mars::reactive {
namespace {

void flatten(const std::vector<std::vector<int>>& lists, Column<std::int64_t>& at,
             Column<std::int32_t>& items) {
  std::vector<std::int64_t> begin{0};
  std::vector<std::int32_t> flat;
  for (const auto& list : lists) {
    flat.insert(flat.end(), list.begin(), list.end());
    begin.push_back(static_cast<std::int64_t>(flat.size()));
  }
  at.assign(std::move(begin));
  items.assign(std::move(flat));
}

std::vector<std::vector<int>> lists(const Column<std::int64_t>& at,
                                    const Column<std::int32_t>& items) {
  std::vector<std::vector<int>> out;
  for (std::size_t k = 0; k + 1 < at.size(); ++k) {
    const auto list =
        items.range(static_cast<std::size_t>(at[k]), static_cast<std::size_t>(at[k + 1]));
    out.emplace_back(list.begin(), list.end());
  }
  return out;
}

}  // namespace

void TeamArrays::check_all() const {
  owner.span();
  touched_at.span();
  touched.span();
  achievers_at.span();
  achievers.span();
}

TeamArrays team_arrays(const Team& team) {
  TeamArrays out;
  out.owner.assign(std::vector<std::int32_t>(team.owner.begin(), team.owner.end()));
  flatten(team.touched_by, out.touched_at, out.touched);
  flatten(team.achievers, out.achievers_at, out.achievers);
  return out;
}

Team team_from_arrays(const TeamArrays& arrays, std::vector<std::string> agents) {
  Team team;
  for (std::string& name : agents)  // as make_team names them
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  team.agents = std::move(agents);
  const auto owner = arrays.owner.span();
  team.owner.assign(owner.begin(), owner.end());
  team.touched_by = lists(arrays.touched_at, arrays.touched);
  team.achievers = lists(arrays.achievers_at, arrays.achievers);
  return team;
}

}  // namespace mars::reactive
