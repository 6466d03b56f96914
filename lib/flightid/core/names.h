// Name matching for error messages: "unknown symbol 'Mqq' (did you mean
// 'Mq'?)".
#pragma once

#include <string>
#include <vector>

namespace flightid {

// Levenshtein edit distance.
int EditDistance(const std::string& a, const std::string& b);

// The candidate closest to `name` when it is plausibly a typo (1 edit for names
// up to 3 characters, else max(2, len/3) edits), else "".
std::string ClosestName(const std::string& name,
                        const std::vector<std::string>& candidates);

// " (did you mean 'X'?)" or "".
std::string DidYouMean(const std::string& name,
                       const std::vector<std::string>& candidates);

}  // namespace flightid
