// Starts `navlang lsp` for .nav files; everything the editor shows comes from the server.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace.getConfiguration("navlang").get("command");
  client = new LanguageClient(
    "navlang",
    "navlang",
    { command, args },
    {
      // Every feature the server offers is registered for these documents only. The server
      // asks for open landmark files itself (a rename edits their unsaved text): selected here,
      // VS Code would offer navlang's formatter, completion and the rest for YAML as well.
      documentSelector: [{ scheme: "file", language: "navlang" }],
      synchronize: {
        // A world file changed on disk re-checks the programs of that world.
        fileEvents: vscode.workspace.createFileSystemWatcher(
          "**/{world.toml,*.yaml,*.yml,*.g2o,*.json,*.txt,*.pgm}"
        ),
      },
    }
  );
  context.subscriptions.push(client);
  client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
