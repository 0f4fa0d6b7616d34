//! The 3-D player page in a real browser: headless Chromium, with the network shut off, opens the
//! page `mopl plan --html` writes, draws its first frame, and shows the plan at two times; the
//! screenshots must not be blank, the bodies alone (`#…&bare`: no path, no controls, no text)
//! must differ between the two times, and the page must log no error and fetch nothing.
//!
//! Chromium is Debian's `chromium` package (`.ci/run` installs it and sets
//! `MOPL_REQUIRE_BROWSER`, so that CI cannot skip this). Elsewhere the test says it is skipped
//! when no browser is found; `MOPL_CHROMIUM` names one that is not on the `PATH`.

use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browser to drive, if there is one.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("MOPL_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let path = std::env::var_os("PATH")?;
    [
        "chromium",
        "chromium-browser",
        "google-chrome-stable",
        "google-chrome",
    ]
    .iter()
    .flat_map(|name| std::env::split_paths(&path).map(move |dir| dir.join(name)))
    .find(|candidate| candidate.is_file())
}

/// The browser, or `None` when the test may be skipped.
fn browser_or_skip() -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        assert!(
            std::env::var_os("MOPL_REQUIRE_BROWSER").is_none(),
            "MOPL_REQUIRE_BROWSER is set but no Chromium was found (install Debian's `chromium`)"
        );
        eprintln!("skipped: no Chromium found (install Debian's `chromium` to run this test)");
    }
    found
}

/// What one headless run printed: standard output and standard error.
struct Run {
    stdout: String,
    stderr: String,
}

/// Opens `page` at `#hash` in headless Chromium, offline, for 1.5 s of virtual time, then
/// `action` (`--screenshot=…` or `--dump-dom`).
fn open(browser: &Path, profile: &Path, page: &Path, hash: &str, action: &str) -> Run {
    let url = format!("file://{}#{hash}", page.display());
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            // No network: every request would go to a proxy that is not there.
            "--proxy-server=127.0.0.1:9",
            "--proxy-bypass-list=<-loopback>",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=960,640",
            "--virtual-time-budget=1500",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(action)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()
        .expect("Chromium starts");
    // A page that never finishes (a script in an endless loop) must fail the test, not hang it.
    let (stdout, stderr) = (drain(child.stdout.take()), drain(child.stderr.take()));
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().expect("Chromium runs") {
            break status;
        }
        if Instant::now() > deadline {
            // The whole process group: the browser's renderers with it.
            let _ = Command::new("kill")
                .args(["-9", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.wait();
            panic!("Chromium did not finish {} within 60 s", page.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (stdout, stderr) = (
        stdout.join().expect("stdout read"),
        stderr.join().expect("stderr read"),
    );
    assert!(status.success(), "Chromium failed: {stderr}");
    Run { stdout, stderr }
}

/// Reads a child's pipe to its end on a thread of its own, so that neither pipe fills up.
fn drain<R: Read + Send + 'static>(pipe: Option<R>) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_string(&mut s);
        }
        s
    })
}

/// The value of attribute `name` on the page's root element, from a DOM dump.
fn root_attribute(dom: &str, name: &str) -> Option<String> {
    let root = &dom[dom.find("<html")?..];
    let root = &root[..root.find('>')?];
    let at = root.find(&format!("{name}=\""))? + name.len() + 2;
    Some(root[at..at + root[at..].find('"')?].to_string())
}

/// RGB pixels of a PNG file, with its width and height.
fn pixels(path: &Path) -> (Vec<[u8; 3]>, u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("the screenshot exists"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "colour screenshots");
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (px, info.width, info.height)
}

/// Plans `scenario` with `mopl plan --html` into `dir` and checks its page in the browser.
fn check_player(browser: &Path, scenario: &str, dir: &Path) {
    let page = dir.join(format!("{scenario}.html"));
    let status = Command::new(env!("CARGO_BIN_EXE_mopl"))
        .args(["plan", scenario, "--seed", "1", "--html"])
        .arg(&page)
        .status()
        .expect("mopl runs");
    assert!(status.success(), "mopl plan {scenario} failed");
    let profile = dir.join(format!("{scenario}-profile"));

    // The first frame is drawn, nothing was fetched, nothing went wrong.
    let run = open(browser, &profile, &page, "t=0.25", "--dump-dom");
    assert_eq!(
        root_attribute(&run.stdout, "data-ready").as_deref(),
        Some("1"),
        "{scenario}: the page drew no frame"
    );
    assert_eq!(
        root_attribute(&run.stdout, "data-errors"),
        None,
        "{scenario}: the page logged errors"
    );
    assert_eq!(
        root_attribute(&run.stdout, "data-resources").as_deref(),
        Some("0"),
        "{scenario}: the page fetched something"
    );
    assert!(
        !run.stderr.contains("CONSOLE") && !run.stderr.contains("Uncaught"),
        "{scenario}: the page wrote to the console:\n{}",
        run.stderr
    );

    // Two times of the animation: a picture each, not blank; the same without the path and
    // the controls, so that what differs between them is the robot and what it carries.
    let shot = |t: &str, bare: &str| {
        let path = dir.join(format!("{scenario}-{t}{bare}.png"));
        let run = open(
            browser,
            &profile,
            &page,
            &format!("t={t}{bare}"),
            &format!("--screenshot={}", path.display()),
        );
        assert!(
            !run.stderr.contains("Uncaught"),
            "{scenario} at {t}: {}",
            run.stderr
        );
        let (px, w, h) = pixels(&path);
        assert_eq!((w, h), (960, 640), "{}", path.display());
        (path, px)
    };
    for t in ["0.25", "0.75"] {
        let (path, px) = shot(t, "");
        // The background is the commonest colour.
        let mut counts = std::collections::HashMap::new();
        for p in &px {
            *counts.entry(*p).or_insert(0usize) += 1;
        }
        let (background, _) = counts
            .into_iter()
            .max_by_key(|&(p, n)| (n, p))
            .expect("pixels");
        let drawn = px.iter().filter(|p| **p != background).count();
        assert!(
            drawn * 20 > px.len(),
            "{}: only {drawn} of {} pixels differ from the background",
            path.display(),
            px.len()
        );
    }
    let (_, a) = shot("0.25", "&bare");
    let (_, b) = shot("0.75", "&bare");
    let moved = a.iter().zip(&b).filter(|(p, q)| p != q).count();
    assert!(
        moved * 200 > a.len(),
        "{scenario}: the bodies at 25 % and 75 % differ in {moved} pixels only"
    );
}

#[test]
fn the_player_draws_and_plays_offline_in_headless_chromium() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("player");
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    for scenario in ["kuka_table", "mobile_blocked"] {
        check_player(&browser, scenario, &dir);
    }
}
