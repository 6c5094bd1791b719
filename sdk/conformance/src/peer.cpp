#include "peer.hpp"

#include <softservo/error.hpp>

#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace softservo::conformance::detail {

namespace {

std::string fresh_directory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "softservo-peer-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("cannot make a directory for the peer in " + pattern);
  return pattern;
}

std::string replace_all(std::string s, const std::string& what, const std::string& with) {
  for (std::size_t at = 0; (at = s.find(what, at)) != std::string::npos; at += with.size())
    s.replace(at, what.size(), with);
  return s;
}

}  // namespace

std::unique_ptr<Peer> Peer::start(const std::vector<std::string>& argv, double ready_timeout) {
  std::unique_ptr<Peer> p(new Peer());
  p->dir_ = fresh_directory();
  std::vector<std::string> args;
  args.reserve(argv.size());
  for (const auto& a : argv) args.push_back(replace_all(a, "{dir}", p->dir_));
  ChildOptions o = capture_both();
  // SOFTSERVO_CONFORMANCE_PEER_STDERR=1: the peer's stderr on the kit's own,
  // to watch it while the checks run.
  if (const char* e = std::getenv("SOFTSERVO_CONFORMANCE_PEER_STDERR"); e && *e && *e != '0')
    o.err = ChildStream::inherit;
  o.environment.push_back("SOFTSERVO_PEER_DIR=" + p->dir_);
  // SIGTERM when the check's process dies: a peer with children of its own
  // (a script that starts a simulator) can end them.
  o.death_signal = SIGTERM;
  try {
    p->child_ = std::make_unique<ChildProcess>(ChildProcess::spawn(args, o));
  } catch (const SpawnError& e) {
    throw Error(std::string("the peer does not start: ") + e.what());
  }
  const double waited_step = 0.02;
  for (double waited = 0; waited < ready_timeout; waited += waited_step) {
    const bool ended = p->child_->poll(waited_step);
    p->out_ += p->child_->take_out();
    if (const auto nl = p->out_.find('\n'); nl != std::string::npos) {
      p->out_.erase(0, nl + 1);
      return p;
    }
    if (ended)
      throw Error("the peer ended before it was ready (" + p->child_->exit().describe() + ")" +
                  (p->stderr_tail().empty() ? "" : ": " + p->stderr_tail()));
  }
  throw Error(
      fmt::format("the peer printed no line on stdout within {} s (print one, flushed, once it accepts "
                  "connections)",
                  ready_timeout));
}

Peer::~Peer() {
  if (child_ && !child_->finished()) {
    if (frozen_) child_->signal(SIGCONT);
    child_->kill();
  }
  std::error_code ec;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
}

void Peer::kill() {
  if (!child_->finished()) child_->kill();
}

void Peer::freeze() {
  child_->signal(SIGSTOP);
  frozen_ = true;
}

void Peer::thaw() {
  child_->signal(SIGCONT);
  frozen_ = false;
}

std::vector<std::string> Peer::lines() {
  child_->poll(0.0);
  out_ += child_->take_out();
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t nl; (nl = out_.find('\n', from)) != std::string::npos; from = nl + 1)
    out.push_back(out_.substr(from, nl - from));
  return out;
}

std::string Peer::stderr_tail() {
  std::string e = child_->err();
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  if (e.size() > 300) e = "..." + e.substr(e.size() - 300);
  for (char& c : e)
    if (c == '\n') c = ' ';
  return e;
}

}  // namespace softservo::conformance::detail

namespace softservo::conformance {

std::vector<std::string> split_command(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote)
        quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < text.size())
        word += text[++i];
      else
        word += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == '\\' && i + 1 < text.size()) {
      word += text[++i];
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote) throw Error(std::string("unclosed ") + quote + " in the peer command: " + text);
  if (in_word) words.push_back(word);
  return words;
}

}  // namespace softservo::conformance
