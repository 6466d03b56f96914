// The files this process has read. Every reader of io/ notes the file it opens
// (io::InputFile, the ULog reader, the batch manifest), and every output set
// (output_set.h) treats the files noted as inputs, besides those its options
// list: no command can replace, or write into a folder that holds, a file it
// has read, whether or not it remembered to name that file. The list lives as
// long as the process (a `batch` run: no row replaces a file another row
// read) unless ForgetInputsRead empties it (the Python module, at each call
// that writes). A fit's JSON notes the files the fit was made from
// (io/fit_files.h), so what is made from a fit never replaces them either.
//
// Thread safety: every function may be called from any thread; a
// ForgetInputsRead while another thread's command runs drops that command's
// inputs too.
#pragma once

#include <string>
#include <vector>

namespace flightid {

// Notes `path` (as given; made absolute against the current folder now).
void NoteInputRead(const std::string& path);

// The files noted so far, absolute, each once, in the order first noted.
std::vector<std::string> InputsRead();

// Empties the list. The command line runs one command per process and never
// needs it; a process that runs one command after another (the Python
// module) calls it where a command that writes begins, so that a fit's folder
// loaded earlier in the session can be written again. A command that writes
// from results in memory names their inputs itself (WriteFitFolder notes the
// files its fit was made from).
void ForgetInputsRead();

}  // namespace flightid
