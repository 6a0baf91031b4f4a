// Checkpoints: the whole state of a run in one binary file, written atomically, so a run killed
// at any moment resumes from its last checkpoint and ends as an uninterrupted run would.
#pragma once
#include <cstdint>
#include <string>

#include "dem/world.h"

namespace dem {

struct Checkpoint {
  uint64_t scenario_fingerprint = 0;  // refuses resuming another scenario
  uint64_t csv_bytes = 0;             // bodies.csv is cut back to this length on resume
  World::State state;
};

// Throws DemError when the file cannot be written (the previous checkpoint is then intact).
void write_checkpoint(const std::string& path, const Checkpoint& c);
// Throws DemError when the file is missing, truncated, of another format version or corrupt.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace dem
