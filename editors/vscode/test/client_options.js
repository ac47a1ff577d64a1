// Runs the extension's `activate` with stand-ins for `vscode` and `vscode-languageclient` and
// prints the options it gives the language client as JSON: what VS Code would register the
// server's features for, checked without VS Code (tests/test_editors.py).
const Module = require("module");
const path = require("path");

let options;
const standIns = {
  vscode: {
    workspace: {
      getConfiguration: () => ({ get: () => ["navlang", "lsp"] }),
      createFileSystemWatcher: (glob) => ({ glob }),
    },
  },
  "vscode-languageclient/node": {
    LanguageClient: class {
      constructor(id, name, server, clientOptions) {
        options = clientOptions;
      }
      start() {}
    },
  },
};
const load = Module._load;
Module._load = function (request, ...rest) {
  return request in standIns ? standIns[request] : load.call(this, request, ...rest);
};
require(path.join(__dirname, "..", "extension.js")).activate({ subscriptions: [] });
process.stdout.write(JSON.stringify(options));
