// Corrupted libraries on the plugin path (plugin/load_probe.hpp,
// plugin/elf_descriptor.cpp): a real plugin library copied and broken in ≥ 20
// ways — text filled with int3 or zeros, a garbled dynamic section or
// relocation table, byte flips, truncations — next to a FIFO, a link to
// /dev/zero, a directory and a 3 GB sparse file, all named *.so. `plugins`,
// `validate` and `run` must still work, each library that could not be
// loaded must be named, and nothing may crash or hang the host.
#include "../command_runner.hpp"

#include <doctest/doctest.h>

#include <elf.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using softservo::testing::run_command;

namespace {

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// [offset, size) of a named section of a 64-bit ELF image.
std::pair<std::size_t, std::size_t> section(const std::vector<char>& elf, const std::string& name) {
  Elf64_Ehdr eh;
  std::memcpy(&eh, elf.data(), sizeof eh);
  auto header = [&](unsigned i) {
    Elf64_Shdr sh;
    std::memcpy(&sh, elf.data() + eh.e_shoff + i * sizeof sh, sizeof sh);
    return sh;
  };
  const Elf64_Shdr names = header(eh.e_shstrndx);
  for (unsigned i = 0; i < eh.e_shnum; ++i) {
    const Elf64_Shdr sh = header(i);
    if (name == elf.data() + names.sh_offset + sh.sh_name) return {sh.sh_offset, sh.sh_size};
  }
  FAIL("no section " << name);
  return {0, 0};
}

struct Corruption {
  std::string file;  // its name in the plugin directory
  bool must_skip;    // a library that cannot possibly load (or is not a file)
};

// Writes every corruption of `source` into `dir`.
std::vector<Corruption> make_corruptions(const std::string& source, const fs::path& dir) {
  const std::vector<char> good = read_bytes(source);
  REQUIRE(good.size() > 4096);
  std::vector<Corruption> out;
  auto put = [&](const std::string& name, const std::vector<char>& bytes, bool must_skip) {
    write_bytes(dir / name, bytes);
    out.push_back({name, must_skip});
  };
  auto filled = [&](const std::string& sec, char value) {
    std::vector<char> b = good;
    const auto [off, size] = section(good, sec);
    std::fill(b.begin() + static_cast<long>(off), b.begin() + static_cast<long>(off + size), value);
    return b;
  };
  put("text-int3.so", filled(".text", static_cast<char>(0xCC)), true);
  put("text-zero.so", filled(".text", 0), true);
  put("init-array-garbled.so", filled(".init_array", static_cast<char>(0x41)), false);  // relocated over at load
  put("dynamic-garbled.so", filled(".dynamic", static_cast<char>(0x5A)), true);
  put("rela-garbled.so", filled(".rela.dyn", static_cast<char>(0x7F)), true);
  put("dynsym-garbled.so", filled(".dynsym", static_cast<char>(0xFF)), false);
  for (unsigned seed = 1; seed <= 8; ++seed) {  // byte flips anywhere: may or may not still load
    std::vector<char> b = good;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> at(64, b.size() - 1);
    for (int k = 0; k < 64; ++k) b[at(rng)] ^= static_cast<char>(1 << (k % 8));
    put("flip-" + std::to_string(seed) + ".so", b, false);
  }
  for (const std::size_t len :
       {std::size_t{0}, std::size_t{16}, std::size_t{63}, std::size_t{1000}, good.size() / 2, good.size() - 1}) {
    put("truncated-" + std::to_string(len) + ".so",
        std::vector<char>(good.begin(), good.begin() + static_cast<long>(len)), true);
  }
  put("text-file.so", std::vector<char>{'h', 'e', 'l', 'l', 'o', '\n'}, true);

  REQUIRE(::mkfifo((dir / "fifo.so").c_str(), 0600) == 0);
  out.push_back({"fifo.so", true});
  fs::create_symlink("/dev/zero", dir / "devzero.so");
  out.push_back({"devzero.so", true});
  fs::create_directory(dir / "directory.so");
  out.push_back({"directory.so", true});
  {
    std::ofstream(dir / "sparse.so").put('\x7f');
    fs::resize_file(dir / "sparse.so", 3ull << 30);  // 3 GiB, no blocks written
  }
  out.push_back({"sparse.so", true});
  return out;
}

}  // namespace

TEST_CASE("corrupted libraries on the plugin path are skipped by name; plugins, validate and run still work") {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "corrupt-plugins";
  fs::remove_all(dir);
  fs::create_directories(dir / "lib");
  // A private probe cache: every corruption is probed in a child here, not answered from an earlier run.
  const std::string env = "XDG_CACHE_HOME=" + (dir / "cache").string() + " ";
  const std::vector<Corruption> corruptions = make_corruptions(SOFTSERVO_CORRUPT_SOURCE, dir / "lib");
  CHECK(corruptions.size() >= 20);
  const std::string host = env + SOFTSERVO_EXE + " --plugin-path " + (dir / "lib").string();

  const auto t0 = std::chrono::steady_clock::now();
  const auto listed = run_command(host + " plugins");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE(listed.output);
  CHECK(listed.exit_code == 0);                                         // not killed by a signal, not exit 2
  CHECK(listed.output.find("feature     point") != std::string::npos);  // the good libraries are still there
  for (const auto& c : corruptions) {
    CAPTURE(c.file);
    if (c.must_skip)
      CHECK(listed.output.find("warning: skipped " + (dir / "lib" / c.file).string() + ": ") != std::string::npos);
  }
  CHECK(listed.output.find("crashed while loading (SIG") != std::string::npos);  // the int3 text, at least
  CHECK(listed.output.find("not a regular file") != std::string::npos);
  MESSAGE("plugins over " << corruptions.size() << " corrupted entries: " << seconds << " s");

  // Answered from the probe cache the second time: the same verdicts.
  const auto again = run_command(host + " plugins");
  CHECK(again.exit_code == 0);
  CHECK(again.output == listed.output);

  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/linear_point_2dof.toml";
  const auto validated = run_command(host + " validate " + config);
  CHECK(validated.exit_code == 0);
  const auto ran = run_command(host + " run " + config + " --quiet --out " + (dir / "run").string());
  CHECK(ran.exit_code == 0);
  CHECK(fs::exists(dir / "run" / "summary.json"));
  fs::remove(dir / "lib" / "sparse.so");
}
