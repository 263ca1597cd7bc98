;;; faces.el --- What mpg-mode does to .mpg files, for run.py -*- lexical-binding: t; -*-

;; editors/emacs/test/ of the mpg project.  usage:
;;   emacs --batch -Q -l faces.el MPG-MODE.EL OUT FILE...
;; Loads mpg-mode.el (which must not need eglot), visits each FILE through `auto-mode-alist',
;; fontifies it and writes to OUT, per file, its major mode and the runs of equal `face'
;; (0-based character offsets, end exclusive); then the eglot registration: with the real eglot
;; when Emacs has one (29 and later), else with a stand-in `eglot' feature that holds only
;; `eglot-server-programs' (Emacs 28, as in Debian 12, has no eglot).

;;; Code:

(defun mpg-test-face-runs ()
  "The runs of the `face' property in the current buffer, as (START END FACE) lists."
  (let ((pos (point-min)) runs)
    (while (< pos (point-max))
      (let ((next (next-single-property-change pos 'face nil (point-max)))
            (face (get-text-property pos 'face)))
        (when face
          (push (list (1- pos) (1- next) (if (listp face) face (list face))) runs))
        (setq pos next)))
    (nreverse runs)))

(let* ((mode-file (pop command-line-args-left))
       (out (pop command-line-args-left))
       (files command-line-args-left)
       (lines '()))
  (setq command-line-args-left nil)
  (push (format "eglot-loaded-before %s" (featurep 'eglot)) lines)
  (load (expand-file-name mode-file) nil t)
  (push (format "eglot-loaded-after %s" (featurep 'eglot)) lines)
  (dolist (file files)
    (let ((coding-system-for-read 'utf-8))
      (with-current-buffer (find-file-noselect file)
        (font-lock-ensure)
        (push (format "file %s %s" major-mode file) lines)
        (dolist (run (mpg-test-face-runs))
          (push (format "face %d %d %s" (nth 0 run) (nth 1 run)
                        (mapconcat #'symbol-name (nth 2 run) ","))
                lines))
        (kill-buffer))))
  (if (require 'eglot nil t)
      (push "eglot real" lines)
    (let ((stand-in (make-temp-file "eglot" nil ".el")))
      (with-temp-file stand-in
        (insert "(defvar eglot-server-programs '((c-mode \"clangd\")))\n(provide 'eglot)\n"))
      (load stand-in nil t)
      (delete-file stand-in))
    (push "eglot stand-in" lines))
  (push (format "eglot-entry %S" (assq 'mpg-mode eglot-server-programs)) lines)
  (with-temp-file out
    (insert (mapconcat #'identity (nreverse lines) "\n") "\n")))

;;; faces.el ends here
