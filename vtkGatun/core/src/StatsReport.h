// Fills EncodeStats / FileInfo section tables from the sections of a file.
#pragma once
#include "Container.h"
#include "MetaSection.h"
#include "gatun/Stats.h"

#include <vector>

namespace gatun {

std::string sectionName(SectionKind kind, uint32_t index, const Meta& meta);
/// Adds `s` to the section of the same name in `total` (or appends it): the size breakdown of a
/// multi-piece file is the sum of its pieces'. Methods that differ between pieces read "mixed".
void addSectionSize(std::vector<SectionSize>& total, const SectionSize& s);

void fillEncodeStats(const std::vector<Section>& sections, const Meta& meta, uint64_t totalBytes, EncodeStats& stats);

} // namespace gatun
