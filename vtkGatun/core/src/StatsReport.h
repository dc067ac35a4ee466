// Fills EncodeStats / FileInfo section tables from the sections of a file.
#pragma once
#include "Container.h"
#include "MetaSection.h"
#include "gatun/Stats.h"

#include <vector>

namespace gatun {

std::string sectionName(SectionKind kind, uint32_t index, const Meta& meta);
void fillEncodeStats(const std::vector<Section>& sections, const Meta& meta, uint64_t totalBytes, EncodeStats& stats);

} // namespace gatun
