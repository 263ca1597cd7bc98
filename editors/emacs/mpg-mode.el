;;; mpg-mode.el --- Major mode for .mpg movement primitive grammars -*- lexical-binding: t; -*-

;; editors/emacs/ of the mpg project: font-lock, comments and indentation for .mpg files, and an
;; eglot entry that starts `mpgc lsp' (diagnostics, hover, definition, completion, rename,
;; formatting).  Load it with (load "/path/to/mpg/editors/emacs/mpg-mode.el").

;;; Code:

(defgroup mpg nil "Movement primitive grammars." :group 'languages)

(defcustom mpg-mpgc-program "mpgc"
  "The mpgc executable; the language server is `mpgc lsp'."
  :type 'string :group 'mpg)

(defconst mpg-font-lock-keywords
  `((,(regexp-opt '("grammar" "module" "use" "library") 'symbols) . font-lock-preprocessor-face)
    (,(regexp-opt '("terminal" "nonterminal" "attributes" "extern" "start" "scheme"
                    "inherited" "synthesized" "threaded" "inout") 'symbols)
     . font-lock-keyword-face)
    (,(regexp-opt '("assert" "for" "in" "let" "if" "then" "else" "and" "or" "not")
                 'symbols)
     . font-lock-keyword-face)
    (,(regexp-opt '("true" "false") 'symbols) . font-lock-constant-face)
    (,(regexp-opt '("number" "int" "bool" "string" "point" "list" "map") 'symbols)
     . font-lock-type-face)
    (,(regexp-opt '("producible" "empty" "len") 'symbols) . font-lock-builtin-face)
    ("^\\s-*\\(\\_<[A-Za-z_][A-Za-z0-9_]*\\_>\\)\\s-*->" 1 font-lock-function-name-face)
    ("\\.\\([A-Za-z_][A-Za-z0-9_]*\\)" 1 font-lock-variable-name-face))
  "Highlighting of `mpg-mode'.")

(defvar mpg-mode-syntax-table
  (let ((table (make-syntax-table)))
    (modify-syntax-entry ?_ "_" table)
    ;; Operators are punctuation, not symbol constituents as in the standard table: otherwise
    ;; `list<string>' or `X->' would be one symbol and miss their highlighting.
    (dolist (c '(?+ ?- ?% ?< ?> ?= ?& ?|))
      (modify-syntax-entry c "." table))
    (modify-syntax-entry ?/ ". 124b" table)
    (modify-syntax-entry ?* ". 23" table)
    (modify-syntax-entry ?\n "> b" table)
    (modify-syntax-entry ?\" "\"" table)
    table)
  "Syntax table of `mpg-mode': // and /* */ comments, double-quoted strings, operators.")

(defun mpg-indent-line ()
  "Indent by two spaces per open brace, as `mpgc fmt' does inside blocks."
  (interactive)
  (let ((depth (save-excursion (beginning-of-line) (car (syntax-ppss)))))
    (save-excursion
      (beginning-of-line)
      (when (looking-at-p "\\s-*}") (setq depth (max 0 (1- depth))))
      (indent-line-to (* 2 depth)))
    (when (< (current-column) (current-indentation)) (back-to-indentation))))

;;;###autoload
(define-derived-mode mpg-mode prog-mode "mpg"
  "Major mode for .mpg movement primitive grammars."
  (setq-local font-lock-defaults '(mpg-font-lock-keywords))
  (setq-local comment-start "// ")
  (setq-local comment-end "")
  (setq-local indent-line-function #'mpg-indent-line))

;;;###autoload
(add-to-list 'auto-mode-alist '("\\.mpg\\'" . mpg-mode))

(with-eval-after-load 'eglot
  (add-to-list 'eglot-server-programs
               `(mpg-mode . (,mpg-mpgc-program "lsp"))))

(provide 'mpg-mode)
;;; mpg-mode.el ends here
