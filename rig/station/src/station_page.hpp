#pragma once
// The operator's page (page/station.html), built into the program: one file, no external assets.
namespace ldvrig::rig {
extern const char* const kStationPage;
}
