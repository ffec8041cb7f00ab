#pragma once
// Reading protobuf text-format files (run configs, experiment manifests)
// with errors that name the file, line and column.
#include <google/protobuf/message.h>

#include <string>

namespace irvic::config {

// The text of the file at `path`; ConfigError "PATH: cannot open the WHAT" when it cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);
// Protobuf text format into `message`; ConfigError naming source:line:column.
void parse_text_format(const std::string& text, const std::string& source, google::protobuf::Message& message);

}  // namespace irvic::config
