"""A safe XML reader that keeps each element's line and column.

URDF files come from anywhere, so the reader is defusedxml's SAX driver with
every dangerous feature refused: no DTD (hence no entity expansion, the
"billion laughs"), no external entities, no network. A refusal or a syntax
error becomes a located diagnostic instead of a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax import SAXParseException
from xml.sax.handler import ContentHandler, feature_external_ges, feature_external_pes
from xml.sax.xmlreader import AttributesImpl

from defusedxml.common import DefusedXmlException
from defusedxml.expatreader import DefusedExpatParser

from kindsl.diagnostics import KindslError, SourceLoc


@dataclass
class Element:
    """An XML element with its position (line and column count from 1)."""

    tag: str
    attrib: dict[str, str]
    loc: SourceLoc
    children: list[Element] = field(default_factory=list)

    def find(self, tag: str) -> Element | None:
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[Element]:
        return [c for c in self.children if c.tag == tag]

    def get(self, key: str, default: str | None = None) -> str | None:
        return self.attrib.get(key, default)


class _Builder(ContentHandler):
    def __init__(self, file: str) -> None:
        super().__init__()
        self.file = file
        self.stack: list[Element] = []
        self.root: Element | None = None

    def startElement(self, name: str, attrs: AttributesImpl) -> None:
        loc = self._here()
        el = Element(name, dict(attrs.items()), loc)
        if self.stack:
            self.stack[-1].children.append(el)
        else:
            self.root = el
        self.stack.append(el)

    def endElement(self, name: str) -> None:
        self.stack.pop()

    def _here(self) -> SourceLoc:
        loc = getattr(self, "_locator", None)  # set by setDocumentLocator
        if loc is None:
            return SourceLoc(self.file)
        # expat's column is 0-based and points at '<'
        return SourceLoc(self.file, loc.getLineNumber() or 0, (loc.getColumnNumber() or 0) + 1)


def parse_xml(text: bytes, file: str) -> Element:
    """Parse XML bytes into an Element tree; raise KindslError with a located message."""
    parser = DefusedExpatParser(forbid_dtd=True, forbid_entities=True, forbid_external=True)
    parser.setFeature(feature_external_ges, False)
    parser.setFeature(feature_external_pes, False)
    builder = _Builder(file)
    parser.setContentHandler(builder)
    builder.setDocumentLocator(parser)  # feed() does not set it, parse() would
    try:
        parser.feed(text)
        parser.close()
    except SAXParseException as e:
        loc = SourceLoc(file, e.getLineNumber() or 0, (e.getColumnNumber() or 0) + 1)
        raise KindslError.single(loc, "xml-syntax", f"malformed XML: {e.getMessage()}") from None
    except DefusedXmlException as e:
        loc = SourceLoc(file, parser.getLineNumber() or 0, (parser.getColumnNumber() or 0) + 1)
        what = type(e).__name__.removesuffix("Forbidden").lower()
        raise KindslError.single(
            loc, "xml-unsafe",
            f"refused unsafe XML ({what}): DTDs and entities are not allowed in a URDF",
            "remove the <!DOCTYPE ...> and <!ENTITY ...> declarations") from None
    if builder.root is None:
        raise KindslError.single(SourceLoc(file, 1, 1), "xml-syntax", "empty XML document")
    return builder.root
