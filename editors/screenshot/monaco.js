// SPDX-License-Identifier: Apache-2.0
// editors/screenshot/: the Monaco side of monaco.py. A small LSP client whose transport is the
// DevTools binding `mpgLsp` (monaco.py passes each message to `mpgc lsp` and back): didOpen and
// incremental didChange from the model, the server's diagnostics as markers, its semantic tokens
// and hovers as Monaco providers. The lexical colours come from the VS Code extension's TextMate
// grammar run by vscode-textmate and vscode-oniguruma, as in VS Code.
'use strict';

const pending = new Map();
let nextId = 1;

/** Sends an LSP request through monaco.py; resolves with its result (rejects on an error). */
function lspRequest(method, params) {
  return new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    window.mpgLsp(JSON.stringify({ id, method, params }));
  });
}

function lspNotify(method, params) {
  window.mpgLsp(JSON.stringify({ method, params }));
}

/** monaco.py calls this with the answer to request `id`. */
window.mpgLspReply = (id, result, error) => {
  const p = pending.get(id);
  pending.delete(id);
  if (error) p.reject(new Error(error.message)); else p.resolve(result);
};

/** An LSP range (0-based, UTF-16) as a Monaco range (1-based, UTF-16). */
function toRange(r) {
  return new monaco.Range(r.start.line + 1, r.start.character + 1, r.end.line + 1,
                          r.end.character + 1);
}

const SEVERITY = () => ({ 1: monaco.MarkerSeverity.Error, 2: monaco.MarkerSeverity.Warning,
                          3: monaco.MarkerSeverity.Info, 4: monaco.MarkerSeverity.Hint });

/** monaco.py calls this with every textDocument/publishDiagnostics for the open document. */
window.mpgDiagnostics = (params) => {
  const model = monaco.editor.getModel(monaco.Uri.parse(params.uri));
  const severity = SEVERITY();
  monaco.editor.setModelMarkers(model, 'mpgc', params.diagnostics.map((d) => {
    const r = toRange(d.range);
    return { severity: severity[d.severity || 1], message: d.message, code: d.code,
             source: d.source, startLineNumber: r.startLineNumber, startColumn: r.startColumn,
             endLineNumber: r.endLineNumber, endColumn: r.endColumn };
  }));
};

// Colours of the theme: VS Code's Dark+ for TextMate scopes (matched by dot-separated prefix,
// as in VS Code), and for the server's semantic token types and modifiers.
const RULES = [
  ['comment', '6a9955'], ['string', 'ce9178'], ['constant.numeric', 'b5cea8'],
  ['constant.language', '569cd6'], ['keyword', 'c586c0'], ['keyword.other', '569cd6'],
  ['keyword.operator', 'd4d4d4'], ['storage', '569cd6'], ['support.type', '4ec9b0'],
  ['support.function', 'dcdcaa'], ['entity.name.function', 'dcdcaa'],
  ['entity.name.namespace', '4ec9b0'], ['variable.other.property', '9cdcfe'],
  ['terminal', '4fc1ff'], ['nonterminal', '4ec9b0'], ['property', '9cdcfe'],
  ['function', 'dcdcaa'], ['namespace', '4ec9b0'], ['parameter', '9cdcfe'],
  ['variable', '9cdcfe'],
];

async function textMateTokens(grammarText, wasmBase64) {
  const [vsctm, onig] = await new Promise((resolve) =>
    require(['vscode-textmate', 'vscode-oniguruma'], (a, b) => resolve([a, b])));
  const wasm = Uint8Array.from(atob(wasmBase64), (c) => c.charCodeAt(0));
  await onig.loadWASM(wasm.buffer);
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({ createOnigScanner: (p) => new onig.OnigScanner(p),
                               createOnigString: (s) => new onig.OnigString(s) }),
    loadGrammar: async () => vsctm.parseRawGrammar(grammarText, 'mpg.tmLanguage.json'),
  });
  const grammar = await registry.loadGrammar('source.mpg');
  class State {
    constructor(stack) { this.stack = stack; }
    clone() { return new State(this.stack); }
    equals(other) { return other instanceof State && other.stack.equals(this.stack); }
  }
  return {
    getInitialState: () => new State(vsctm.INITIAL),
    tokenize(line, state) {
      const r = grammar.tokenizeLine(line, state.stack);
      return { endState: new State(r.ruleStack),
               tokens: r.tokens.map((t) => ({ startIndex: t.startIndex,
                                              scopes: t.scopes[t.scopes.length - 1] })) };
    },
  };
}

function showProblems(uri) {
  const markers = monaco.editor.getModelMarkers({ resource: uri });
  const box = document.getElementById('problems');
  box.replaceChildren();
  const title = document.createElement('div');
  title.className = 'title';
  title.textContent = `Problems (${markers.length})`;
  box.append(title);
  for (const m of markers) {
    const row = document.createElement('div');
    const icon = document.createElement('span');
    const error = m.severity === monaco.MarkerSeverity.Error;
    icon.className = error ? 'err' : 'warn';
    icon.textContent = error ? '\u2716 ' : '\u26A0 ';
    const pos = document.createElement('span');
    pos.className = 'pos';
    pos.textContent = ` [Ln ${m.startLineNumber}, Col ${m.startColumn}]`;
    row.append(icon, m.message.split('\n')[0], pos);
    box.append(row);
  }
}

/** Opens `cfg.text` as `cfg.uri` in a Monaco editor wired to the server; resolves when shown. */
window.mpgStart = (cfg) => new Promise((resolve) => {
  require.config({ paths: { vs: 'node_modules/monaco-editor/min/vs',
                            'vscode-textmate': 'node_modules/vscode-textmate/release/main',
                            'vscode-oniguruma': 'node_modules/vscode-oniguruma/release/main' } });
  require(['vs/editor/editor.main'], async () => {
    monaco.languages.register({ id: 'mpg', extensions: ['.mpg'] });
    monaco.languages.setTokensProvider('mpg', await textMateTokens(cfg.grammar, cfg.wasm));
    monaco.editor.defineTheme('mpg-dark', {
      base: 'vs-dark', inherit: true, colors: {},
      rules: RULES.map(([token, foreground]) => ({ token, foreground })),
    });
    const legend = cfg.legend;
    monaco.languages.registerDocumentSemanticTokensProvider('mpg', {
      getLegend: () => legend,
      provideDocumentSemanticTokens: async (model) => {
        const r = await lspRequest('textDocument/semanticTokens/full',
                                   { textDocument: { uri: model.uri.toString(true) } });
        return { data: new Uint32Array(r.data) };
      },
      releaseDocumentSemanticTokens: () => {},
    });
    monaco.languages.registerHoverProvider('mpg', {
      provideHover: async (model, pos) => {
        const r = await lspRequest('textDocument/hover', {
          textDocument: { uri: model.uri.toString(true) },
          position: { line: pos.lineNumber - 1, character: pos.column - 1 } });
        return r && { contents: [{ value: r.contents.value }], range: r.range && toRange(r.range) };
      },
    });
    const uri = monaco.Uri.parse(cfg.uri);
    const model = monaco.editor.createModel(cfg.text, 'mpg', uri);
    document.getElementById('tab').textContent = cfg.title;
    monaco.editor.onDidChangeMarkers(() => showProblems(uri));
    const editor = monaco.editor.create(document.getElementById('editor'), {
      model, theme: 'mpg-dark', 'semanticHighlighting.enabled': true, minimap: { enabled: false },
      fontFamily: 'DejaVu Sans Mono', fontSize: 13, automaticLayout: true, hover: { delay: 0, above: false },
      scrollBeyondLastLine: false,
    });
    let version = 1;
    lspNotify('textDocument/didOpen', { textDocument: { uri: cfg.uri, languageId: 'mpg', version,
                                                        text: model.getValue() } });
    model.onDidChangeContent((e) => lspNotify('textDocument/didChange', {
      textDocument: { uri: cfg.uri, version: ++version },
      contentChanges: e.changes.map((c) => ({
        range: { start: { line: c.range.startLineNumber - 1, character: c.range.startColumn - 1 },
                 end: { line: c.range.endLineNumber - 1, character: c.range.endColumn - 1 } },
        rangeLength: c.rangeLength, text: c.text })),
    }));
    window.mpgEditor = editor;
    resolve(true);
  });
});

/** Types `text` at a 1-based line and column, as a keystroke would. */
window.mpgType = (line, column, text) => {
  mpgEditor.executeEdits('mpg', [{ range: new monaco.Range(line, column, line, column), text }]);
};

/** Puts the cursor on (line, column) and shows the hover there (editor.action.showHover). */
window.mpgHover = (line, column) => {
  mpgEditor.focus();
  mpgEditor.setPosition({ lineNumber: line, column });
  mpgEditor.trigger('mpg', 'editor.action.showHover', {});
};

/** What is on screen, for monaco.py's checks: markers, the hover's text, words' colours. */
window.mpgShown = (words) => {
  const hover = document.querySelector('.monaco-hover:not(.hidden) .monaco-hover-content');
  const color = {};
  for (const span of document.querySelectorAll('.view-line span span')) {
    const text = span.textContent.replace(/\u00a0/g, ' ');  // Monaco draws spaces as nbsp
    for (const w of words) {  // the first span that is `w`, or starts with it if `w` ends in ' '
      if (!(w in color) && (text === w || (w.endsWith(' ') && text.startsWith(w)))) {
        color[w] = getComputedStyle(span).color;
      }
    }
  }
  return { markers: monaco.editor.getModelMarkers({}).map((m) => ({
             line: m.startLineNumber, column: m.startColumn, endColumn: m.endColumn,
             severity: m.severity, message: m.message })),
           hover: hover ? hover.innerText : null, color };
};
