"""report/index.html in a real browser: loads cleanly, links resolve, the status filter
works, nothing overflows at phone width, and the page is complete without JavaScript."""
import pytest

from claims import Status

pytestmark = pytest.mark.slow   # CI (.ci/run) runs it; `-m "not slow"` leaves it out locally

DESKTOP, PHONE = 1400, 390   # px: a desktop window and a phone held upright

STATUSES = [s.value for s in Status]


def _load(driver, url):
    driver.get(url)
    driver.execute_script("return document.readyState")
    return driver


@pytest.fixture(scope="module")
def desktop(browser, page_url):
    return _load(browser(DESKTOP), page_url)


@pytest.fixture(scope="module")
def phone(browser, page_url):
    return _load(browser(PHONE), page_url)


@pytest.fixture(scope="module")
def no_js(browser, page_url):
    return _load(browser(DESKTOP, javascript=False), page_url)


def test_no_console_errors(desktop):
    assert [e for e in desktop.get_log("browser") if e["level"] == "SEVERE"] == []


IMAGES_NOT_LOADED = """return [...document.images]
  .filter(i => !(i.complete && i.naturalWidth > 0 && i.getBoundingClientRect().width > 0))
  .map(i => i.getAttribute('src'));"""


def test_every_image_loaded(desktop):
    assert (desktop.execute_script("return document.images.length") > 0,
            desktop.execute_script(IMAGES_NOT_LOADED)) == (True, [])


def test_every_internal_link_has_a_target(desktop):
    missing = desktop.execute_script("""return [...document.querySelectorAll('a[href^="#"]')]
      .map(a => decodeURIComponent(a.getAttribute('href').slice(1)))
      .filter(id => !document.getElementById(id));""")
    assert missing == []


def test_headings_descend_one_level_at_a_time(desktop):
    levels = desktop.execute_script(
        "return [...document.querySelectorAll('h1,h2,h3,h4,h5,h6')].map(h => +h.tagName[1]);")
    assert (levels[0], [b for a, b in zip(levels, levels[1:]) if b > a + 1]) == (1, [])


def test_language_and_viewport_are_declared(desktop):
    assert desktop.execute_script(
        "return [document.documentElement.lang, !!document.querySelector('meta[name=viewport]')];"
    ) == ["en", True]


SHOWN = """return Object.fromEntries(%s.map(s => [s,
  [...document.querySelectorAll('article.claim[data-status="' + s + '"]')]
    .filter(a => a.offsetParent !== null).length]));"""


@pytest.mark.parametrize("status", STATUSES)
def test_status_filter_hides_exactly_that_status(desktop, status):
    shown = SHOWN % STATUSES
    before = desktop.execute_script(shown)
    box = desktop.find_element("css selector", f"#status-filter input[value='{status}']")
    box.click()
    hidden = desktop.execute_script(shown)
    box.click()
    after = desktop.execute_script(shown)
    assert (hidden, after) == ({**before, status: 0}, before)


def test_nothing_overflows_at_phone_width(phone, screenshots):
    phone.save_screenshot(str(screenshots / "report-phone.png"))
    width, scroll, client = phone.execute_script(
        "const e = document.documentElement; return [window.innerWidth, e.scrollWidth, e.clientWidth];")
    assert (width <= PHONE, scroll <= client) == (True, True)


def test_without_javascript_every_claim_shows_and_the_filter_is_absent(no_js, fresh_report):
    shown = no_js.execute_script("""return [
      [...document.querySelectorAll('article.claim')].filter(a => a.offsetParent !== null).length,
      document.getElementById('status-filter').offsetParent === null];""")
    assert shown == [len(fresh_report.records), True]


# --- the reader's surface: key findings, titles, search, equation index, figures, prose ---

def test_key_findings_come_first_and_link_their_claims(desktop):
    first, links = desktop.execute_script("""
      const main = document.querySelector('main');
      const k = document.getElementById('key-findings');
      return [main.firstElementChild === k,
              [...k.querySelectorAll('li')].map(li => !!li.querySelector('a[href^="#"]'))];""")
    assert (first, 5 <= len(links) <= 8, all(links)) == (True, True, True)


def test_every_claim_is_headed_by_a_title_beside_its_id(desktop):
    bad = desktop.execute_script("""return [...document.querySelectorAll('article.claim')]
      .filter(a => { const h = a.querySelector('h4');
                     return !h.querySelector('.title-id code') || h.textContent.trim().startsWith(a.id); })
      .map(a => a.id);""")
    assert bad == []


def _shown_ids(driver):
    return driver.execute_script("""return [...document.querySelectorAll('article.claim')]
      .filter(a => !a.hidden).map(a => a.id);""")


def test_search_filters_claims_by_their_text(desktop):
    box = desktop.find_element("css selector", "#search-box")
    box.send_keys("Macvicar-Whelan")
    shown = _shown_ids(desktop)
    box.clear()
    box.send_keys(" ")   # an input event with an empty query shows every claim again
    assert ("fuzzy-table1-macvicar-whelan" in shown, len(shown) < 10,
            len(_shown_ids(desktop)) > 50) == (True, True, True)


def test_a_link_to_a_filtered_claim_reveals_it(desktop):
    box = desktop.find_element("css selector", "#status-filter input[value='holds']")
    box.click()                        # hide every claim that holds, hurwitz-62 among them
    hidden = desktop.execute_script("return document.getElementById('hurwitz-62').hidden")
    desktop.execute_script("document.querySelector('#equations a[href=\"#hurwitz-62\"]').click()")
    revealed = not desktop.execute_script("return document.getElementById('hurwitz-62').hidden")
    if not box.is_selected():
        box.click()
    assert (hidden, revealed) == (True, True)


def test_the_equation_index_lists_every_equation_and_links_its_claims(desktop):
    rows = desktop.execute_script("""return Object.fromEntries([...document.querySelectorAll(
      '#equations tbody tr')].map(r => [r.cells[0].textContent,
      [...r.querySelectorAll('a')].map(a => a.getAttribute('href').slice(1))]));""")
    assert ("(47)" in rows, "sim-47-pointwise" in rows["(47)"], "hurwitz-62" in rows["(62)"]) == \
        (True, True, True)


def test_figures_fit_the_phone_viewport(phone, screenshots):
    phone.execute_script("document.getElementById('figures').scrollIntoView()")
    phone.save_screenshot(str(screenshots / "report-phone-figures.png"))
    too_wide = phone.execute_script("""return [...document.querySelectorAll('figure img')]
      .filter(i => i.getBoundingClientRect().right > window.innerWidth + 1).map(i => i.src);""")
    assert too_wide == []


def test_the_rendered_page_prints_no_mangled_pattern(desktop):
    import re
    from claims._format import NEVER_PRINTED as PATTERNS
    text = desktop.execute_script("return document.querySelector('main').innerText")
    found = {name: m.group() for name, p in PATTERNS.items() if (m := re.search(p, text))}
    assert found == {}


# What the phone shows of each figure: the narrow rendering where there is one, and text no
# smaller than reproduce.figures._style.PHONE_TEXT_PX less a margin for the page's padding.
FIGURES_SHOWN = """return [...document.querySelectorAll('figure[id^="figure-"] img')].map(i =>
  [i.closest('figure').id.slice(7), decodeURIComponent(i.currentSrc.split('/').pop()),
   i.getBoundingClientRect().width]);"""


def test_at_phone_width_each_figure_shows_its_narrow_image_with_readable_text(phone, fresh_report):
    import re
    from reproduce.paths import narrow_name
    narrow = {f.name for f in fresh_report.figures
              if fresh_report.layout.figure(narrow_name(f.name)).is_file()}
    wrong, tiny = [], {}
    for name, shown, width in phone.execute_script(FIGURES_SHOWN):
        expected = f"{narrow_name(name) if name in narrow else name}.svg"
        if shown != expected:
            wrong.append((name, shown))
        svg = (fresh_report.layout.figures / shown).read_text()
        view = float(re.search(r'viewBox="0 0 ([\d.]+)', svg).group(1))
        least = min(float(s) for s in re.findall(r"font-size: ([\d.]+)px", svg)) * width / view
        if least < 9.5:
            tiny[name] = round(least, 1)
    assert (wrong, tiny) == ([], {})


def test_at_desktop_width_each_figure_shows_its_wide_image(desktop):
    shown = desktop.execute_script(FIGURES_SHOWN)
    assert [n for n, src, _ in shown if src != f"{n}.svg"] == []
