"""A report page as a list of blocks (headings, paragraphs, bullets, tables, images), rendered to
Markdown or to HTML."""

import html
import re

_STYLE = ("<style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
          "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:2px 6px}"
          "img{max-width:100%}</style></head><body>")


def _marked(text):
    """HTML-escaped text with the two Markdown marks the pages use: **bold**, `code`."""
    out = html.escape(str(text))
    out = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", out)
    return re.sub(r"`(.+?)`", r"<code>\1</code>", out)


def markdown_table(header, rows):
    """A Markdown table (a | inside a cell is escaped)."""
    cells = lambda r: "| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |"
    return "\n".join([cells(header), "|" + "---|" * len(header)] + [cells(r) for r in rows])


class Doc:
    """Blocks rendered to Markdown (markdown()), a styled HTML page (html()) or an unstyled one
    (plain_html(): text escaped only, a bullet as its own '- ' paragraph)."""

    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def bullets(self, items):
        self.blocks.append(("ul", items))

    def table(self, header, rows):
        self.blocks.append(("table", header, rows))

    def image(self, path, caption, captioned=True):
        """An image with its caption below it, or (captioned=False) the caption as alt text only."""
        self.blocks.append(("img", path, caption, captioned))

    def markdown(self):
        out = []
        for b in self.blocks:
            if b[0] == "h":
                out.append("#" * b[1] + " " + b[2])
            elif b[0] == "p":
                out.append(b[1])
            elif b[0] == "ul":
                out.append("\n".join("- " + x for x in b[1]))
            elif b[0] == "table":
                out.append(markdown_table(b[1], b[2]))
            elif b[0] == "img":
                out.append(f"![{b[2]}]({b[1]})" + (f"\n\n*{b[2]}*" if b[3] else ""))
        return "\n\n".join(out) + "\n"

    def html(self, title):
        head = ["<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
                f"<title>{_marked(title)}</title>", _STYLE]
        return "\n".join(head + self._html_blocks(_marked, plain=False) + ["</body></html>"]) + "\n"

    def plain_html(self):
        return ("<!doctype html><html><body>"
                + "\n".join(self._html_blocks(html.escape, plain=True)) + "</body></html>\n")

    def _html_blocks(self, e, plain):
        out = []
        for b in self.blocks:
            if b[0] == "h":
                out.append(f"<h{b[1]}>{e(b[2])}</h{b[1]}>")
            elif b[0] == "p":
                out.append(f"<p>{e(b[1])}</p>")
            elif b[0] == "ul" and plain:
                out += [f"<p>{e('- ' + x)}</p>" for x in b[1]]
            elif b[0] == "ul":
                out.append("<ul>" + "".join(f"<li>{e(x)}</li>" for x in b[1]) + "</ul>")
            elif b[0] == "table":
                head = "".join(f"<th>{e(str(c))}</th>" for c in b[1])
                body = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>"
                               for r in b[2])
                out.append(f"<table><tr>{head}</tr>{body}</table>")
            elif b[0] == "img" and b[3]:
                out.append(f"<figure><img src=\"{e(b[1])}\" alt=\"{e(b[2])}\">"
                           f"<figcaption>{e(b[2])}</figcaption></figure>")
            elif b[0] == "img":
                out.append(f'<img src="{e(b[1])}">')
        return out
