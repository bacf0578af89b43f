// The Mien script language, syntactic part (tokens: MienLexer.g4). The tree is flat on purpose:
// lines, speakers and turns are recovered from NEWLINE and SPEAKER tokens by the front end, so a
// syntax error in one line never derails the structure of the others.
parser grammar MienParser;
options { tokenVocab = MienLexer; }

file        : element* EOF ;
element     : directive | textItem | NEWLINE | stray ;

textItem    : WORD | PUNCT | EMOTICON | ESCAPE | SPEAKER | pointEmblem | span ;
stray       : STRAY_RBRACK | RBRACE ;

pointEmblem : LBRACK emblemBody RBRACK ;
span        : LBRACE emblemBody COLON spanItem* RBRACE ;
spanItem    : textItem | NEWLINE | STRAY_RBRACK ;

emblemBody  : emblemRef (PLUS emblemRef)* modifier* ;
emblemRef   : IDENT | AU_REF | STRING | NUMBER ;
modifier    : IDENT EQ value | value ;
value       : NUMBER | PERCENT | DURATION | IDENT | STRING | AU_REF ;

directive   : AT IDENT arg* block? (D_END | EOF) ;
arg         : IDENT | STRING | NUMBER | DURATION | PERCENT | AU_REF | COMMA | EQ | PLUS ;
block       : LCURLY SEP* (field (SEP+ field)*)? SEP* RCURLY ;
field       : IDENT arg* ;
