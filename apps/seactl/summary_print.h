#pragma once

#include <string>

#include "json_writer.h"
#include "seactl/run/run_session.h"

namespace seactl::apps {

/// The run summary as a table for people: measured figures first, then the ground truth of a
/// simulator, marked as such.
std::string summary_text(const run::RunSummary& s);
/// The run summary's keys, written into the JSON object `j` has open.
void write_summary_json(JsonWriter& j, const run::RunSummary& s);

}  // namespace seactl::apps
