#pragma once
// Results files of BOP-evaluated detectors (the BOP challenge's CSV format, one estimate a line):
//
//   scene_id,im_id,obj_id,score,R,t,time
//   1,3,5,0.92,r11 r12 r13 r21 r22 r23 r31 r32 r33,tx ty tz,0.41
//
// R is the rotation model -> camera, row-major, space-separated; t is in millimetres; time is the
// detector's seconds for the whole image (-1 when unknown). The core holds metres, so t is
// converted here.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gts/dataset/hypothesis.h"

namespace gts {

struct BopResultsReadOptions {
  // When set, declared = score >= scoreThreshold; otherwise every estimate is declared, since a
  // BOP results file lists what the method reports.
  std::optional<double> scoreThreshold;
};

struct BopResults {
  HypothesisSet hypotheses;  // source Imported, origin = the file
  // What the reader assumed or worked around, in words for the user (e.g. no header line).
  std::vector<std::string> notes;
};

// Reads a results file. Accepts CRLF line ends, a UTF-8 byte-order mark, blank lines, spaces
// around fields and a missing header line (BOP requires it; its absence is noted). A negative
// time means "unknown". A rotation within 1e-3 (max |R^T R - I| entry) of orthonormal is
// re-orthonormalised, since files written with few digits are slightly off; a larger deviation
// or a reflection is an error. Throws gts::Error naming the file, the line number and the
// problem: wrong column count, a field that is not a number, R without 9 or t without 3 numbers,
// NaN or infinite values, negative ids.
BopResults readBopResults(const std::filesystem::path& file,
                          const BopResultsReadOptions& options = {});

// A BOP test targets file (test_targets_bop19.json: a list of {"scene_id", "im_id", "obj_id",
// "inst_count"}): the images a results file is evaluated on, as (scene_id, im_id), ascending and
// each once. Throws gts::Error naming the file and the entry that is wrong.
std::vector<HypothesisSet::ViewKey> readBopTargetViews(const std::filesystem::path& file);

struct BopResultsWriteOptions {
  // Only declared hypotheses by default: the file then says what the detector reports, and
  // reading it back gives the same declared set.
  bool declaredOnly = true;
};

// Writes the set atomically, views in ascending (scene, image) order. t is written in mm with 6
// decimals (1e-9 m), R and score with the shortest digits that read back exactly. Number
// formatting ignores the C locale (a GUI may have set one with a decimal comma). Throws
// gts::Error naming the file when it cannot be written or a hypothesis has a non-finite pose or
// score.
void writeBopResults(const std::filesystem::path& file, const HypothesisSet& hypotheses,
                     const BopResultsWriteOptions& options = {});

}  // namespace gts
