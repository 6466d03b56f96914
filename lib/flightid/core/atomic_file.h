// Outputs are complete or absent: every file is written to a temporary beside
// its final path, flushed and closed, and only when all are written are they
// renamed into place (rename(2) is atomic within a file system). An existing
// output is replaced only by a complete new one.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace flightid {

// Creates missing parent folders. Throws InputError naming the path when a file
// cannot be written; the temporaries are then removed and no final path is
// touched.
void WriteFilesAtomically(
    const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace flightid
