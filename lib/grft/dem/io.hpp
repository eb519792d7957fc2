// Saved states: beds (.grftbed) and checkpoints share one versioned binary
// format, little-endian, ending in an FNV-1a 64-bit checksum of all bytes
// before it:
//
//   "GRFTDEM\0"  magic (8 bytes)
//   u32 version (= kStateFormatVersion), u32 kind (0 bed, 1 checkpoint)
//   medium (name, k, G_n, μ_pp, μ_body, μ_wall, x_t, ρ, d_small, d_large, f_large)
//   species, walls, gravity, box, background damping, μ_pp override
//   engine options (dt, skin, guard, v_max, min steps, reorder)
//   step, neighbor builds, N, then per particle: id, species, flags, x, v, f, x_build
//   u64 checksum
//
// Everything needed to continue bit for bit is in the file: the forces of the
// last evaluation (velocity Verlet kicks with them first) and the positions
// the neighbor list was built from (so the restored list, and thus the order
// of summation, is the same).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "grft/core/enum_table.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

inline constexpr std::uint32_t kStateFormatVersion = 1;

enum class StateKind : std::uint32_t { BED = 0, CHECKPOINT = 1 };
inline constexpr EnumTable<StateKind, 2> kStateKindNames{
    {{{StateKind::BED, "bed"}, {StateKind::CHECKPOINT, "checkpoint"}}}};
constexpr const auto& EnumNames(StateKind) { return kStateKindNames; }

/// The FNV-1a 64-bit checksum a state file ends with, of every byte before it.
std::uint64_t StateChecksum(std::string_view bytes);

/// Serialises the simulation (scene, options, full dynamic state).
std::string SerializeState(const Simulation& sim, StateKind kind);
/// Writes atomically (temporary + rename).
void SaveState(const Simulation& sim, StateKind kind, const std::filesystem::path& path);

struct LoadedState {
  Scene scene;
  EngineOptions options;
  Particles particles;
  long step = 0;
  long builds = 0;
  std::vector<Vec3> x_build;
  StateKind kind = StateKind::BED;
};
/// Parses; throws grft::Error naming the file for a wrong magic, an
/// unsupported version, a truncated file or a checksum mismatch.
LoadedState ParseState(const std::string& bytes, const std::string& source);
LoadedState LoadState(const std::filesystem::path& path);
/// Builds a simulation that continues the saved one bit for bit (threads
/// may differ: results do not depend on it).
Simulation RestoreSimulation(const LoadedState& s, int threads);

/// Legacy-VTK polydata of the particles (points with radius, velocity,
/// id, species) for ParaView; written atomically.
void WriteVtk(const Simulation& sim, const std::filesystem::path& path);

}  // namespace grft::dem
