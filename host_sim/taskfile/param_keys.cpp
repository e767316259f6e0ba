// Task-file keys of the parameters gcmsc::validate() names: the third column of core's
// ParamField list (GCMSC_PARAM_FIELDS, core/gcmsc/params.hpp), so a field's code name and its
// task-file key are declared on one line.
#include <iterator>

#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::taskfile {

std::string keyFor(ParamField f) {
#define GCMSC_TASKFILE_KEY(id, name, key) key,
  static constexpr const char* kKeys[] = {GCMSC_PARAM_FIELDS(GCMSC_TASKFILE_KEY)};
#undef GCMSC_TASKFILE_KEY
  static_assert(std::size(kKeys) == enumCount<ParamField>(), "one key per ParamField");
  const auto i = static_cast<std::size_t>(f);
  return i < std::size(kKeys) ? kKeys[i] : "";
}

}  // namespace gcmsc::taskfile
