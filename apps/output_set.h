#pragma once
// An app's output folder, written as a set: the files go to a temporary folder beside it, and commit() puts them in
// place at once, with outputs.json naming them. A run that fails leaves the previous set as it was; a run that
// succeeds leaves exactly its own files; nothing else of the user's is ever deleted.

#include <string>

namespace facade::app {

class OutputSet
{
public:
  /// \p folder must be absent, empty, or hold a previous run's set (an outputs.json naming every file in it, and
  /// nothing else); otherwise UsageError saying why. Creates the temporary folder beside it (IoError if it cannot).
  explicit OutputSet(const std::string& folder);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Where to write output \p name (a file name, no folders) for this run.
  std::string path(const std::string& name) const;
  /// The temporary folder itself, for writers that take a folder (a dataset's).
  const std::string& staging() const { return temp_; }
  /// The final folder, for messages.
  const std::string& folder() const { return folder_; }

  /// Writes outputs.json (the files written, sorted), then puts the set in place of the folder's previous content
  /// in one rename (an exchange when the folder exists) and removes the previous set. IoError if it cannot; the
  /// previous set then stays.
  void commit();

private:
  std::string folder_;
  std::string temp_;
  bool committed_ = false;
};

/// The manifest's name in every output set.
constexpr const char* kManifestName = "outputs.json";

}  // namespace facade::app
