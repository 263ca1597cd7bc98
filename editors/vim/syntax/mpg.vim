" Vim syntax file for .mpg movement primitive grammars (editors/vim/). Semantic highlighting
" (terminals versus non-terminals, attribute kinds) comes from `mpgc lsp` in Neovim.
if exists('b:current_syntax')
  finish
endif

syn keyword mpgHeader grammar module use library
syn keyword mpgStorage terminal nonterminal attributes extern start scheme
syn keyword mpgModifier inherited synthesized threaded inout
syn keyword mpgControl assert for in let if then else
syn keyword mpgOperator and or not
syn keyword mpgBoolean true false
syn keyword mpgType number int bool string point list map
syn keyword mpgBuiltin producible empty len min max range append remove
syn match mpgNumber "\<\d\+\(\.\d\+\)\=\([eE][+-]\=\d\+\)\=\>"
syn match mpgArrow "->"
syn match mpgAlternative "|"
syn match mpgRuleHead "^\s*\h\w*\ze\s*->"
syn match mpgAttribute "\.\zs\h\w*"
syn match mpgEscape +\\[\\"nt]+ contained
syn region mpgString start=+"+ skip=+\\"+ end=+"+ contains=mpgEscape oneline
syn keyword mpgTodo TODO FIXME XXX contained
syn match mpgLineComment "//.*$" contains=mpgTodo
syn region mpgBlockComment start="/\*" end="\*/" contains=mpgTodo

hi def link mpgHeader Include
hi def link mpgStorage StorageClass
hi def link mpgModifier StorageClass
hi def link mpgControl Statement
hi def link mpgOperator Operator
hi def link mpgBoolean Boolean
hi def link mpgType Type
hi def link mpgBuiltin Function
hi def link mpgNumber Number
hi def link mpgArrow Operator
hi def link mpgAlternative Operator
hi def link mpgRuleHead Identifier
hi def link mpgAttribute Identifier
hi def link mpgString String
hi def link mpgEscape SpecialChar
hi def link mpgTodo Todo
hi def link mpgLineComment Comment
hi def link mpgBlockComment Comment

let b:current_syntax = 'mpg'
