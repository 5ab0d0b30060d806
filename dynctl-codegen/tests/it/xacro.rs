//! xacro without the oracle: errors name the file and line in the xacro source (through
//! includes, macro expansion and the URDF checks of the expanded robot), xacro content read as
//! plain URDF is refused (never read as a smaller robot), a plain URDF expands to itself, and
//! packages resolve through the map, `package://` and `ROS_PACKAGE_PATH`. The comparison with
//! PyPI's xacro is `tests/tests/it/xacro_conformance.rs`.

use dynctl_codegen::{
    load_description, load_model, parse_urdf, parse_with, Error, ErrorKind, Format, Model,
    ParseOptions, XacroOptions,
};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A file under the workspace's `tests/data/xacro/`.
fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/xacro")
        .join(rel)
}

/// The packages of the corpus.
fn packages() -> XacroOptions {
    XacroOptions::default().package("dynctl_parts", data("packages/dynctl_parts"))
}

/// Loads `rel` (named so in messages) with `options`.
fn load(rel: &str, options: &XacroOptions) -> Result<Model, Error> {
    load_description(data(rel), rel, ParseOptions::default(), options).map(|l| l.parsed.model)
}

/// The 1-based line of the first line of `rel` holding `needle`.
fn line_of(rel: &str, needle: &str) -> usize {
    let text = std::fs::read_to_string(data(rel)).unwrap();
    1 + text
        .lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle} not in {rel}"))
}

/// The error of loading `rel`, which must fail.
fn error(rel: &str) -> Error {
    match load(rel, &packages()) {
        Ok(m) => panic!("{rel} loaded: {m:?}"),
        Err(e) => e,
    }
}

#[test]
fn an_undefined_property_names_its_file_and_line() {
    let rel = "errors/undefined_property.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.kind(), ErrorKind::Xacro);
    assert_eq!(e.file(), rel);
    assert_eq!(e.line(), Some(line_of(rel, "${prefix}arm")), "{e}");
    assert!(e.detail().contains("name 'prefix' is not defined"), "{e}");
    assert!(
        e.to_string().starts_with(&format!("{rel}:6: xacro: ")),
        "{e}"
    );
}

#[test]
fn a_missing_include_names_the_include_element() {
    let rel = "errors/missing_include.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.kind(), ErrorKind::Io);
    assert_eq!(e.file(), rel);
    assert_eq!(e.line(), Some(line_of(rel, "does_not_exist")), "{e}");
    assert!(e.detail().contains("parts/does_not_exist.xacro"), "{e}");
}

#[test]
fn a_bad_expression_names_its_file_and_line() {
    let rel = "errors/bad_expression.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.kind(), ErrorKind::Xacro);
    assert_eq!(e.line(), Some(line_of(rel, "${l * / 2}")), "{e}");
    assert!(e.detail().contains("l * / 2"), "{e}");
}

#[test]
fn an_error_inside_an_included_macro_names_the_macro_body_and_the_call() {
    let rel = "errors/in_macro.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.kind(), ErrorKind::Xacro);
    assert_eq!(e.file(), "errors/lib.xacro", "{e}");
    assert_eq!(
        e.line(),
        Some(line_of("errors/lib.xacro", "${name_mass}")),
        "{e}"
    );
    let call = format!(
        "in macro `body` called at {rel}:{}",
        line_of(rel, "<xacro:body")
    );
    assert!(e.detail().contains(&call), "{e}");
}

#[test]
fn a_urdf_error_in_an_expanded_macro_names_the_xacro_source() {
    let rel = "errors/urdf_in_macro.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.kind(), ErrorKind::ZeroAxis, "{e}");
    assert_eq!(e.file(), "errors/lib.xacro", "{e}");
    // The URDF checks locate a joint's errors at the joint element.
    assert_eq!(
        e.line(),
        Some(line_of("errors/lib.xacro", "<joint name")),
        "{e}"
    );
    assert!(e.detail().contains("arm_joint"), "{e}");
}

#[test]
fn a_lazy_property_error_names_the_property_definition() {
    let rel = "errors/lazy.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.line(), Some(line_of(rel, "name=\"length\"")), "{e}");
    assert!(e.detail().contains("name 'segment' is not defined"), "{e}");
}

#[test]
fn unknown_xacro_elements_and_arguments_are_errors_naming_them() {
    let rel = "errors/unknown_element.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.line(), Some(line_of(rel, "xacro:loop")), "{e}");
    assert!(e.detail().contains("<xacro:loop>"), "{e}");
    let rel = "errors/undefined_arg.urdf.xacro";
    let e = error(rel);
    assert_eq!(e.line(), Some(4), "{e}");
    assert!(e.detail().contains("$(arg base_name)"), "{e}");
    // The argument given, the file loads.
    let given = packages().arg("base_name", "base");
    assert_eq!(load(rel, &given).unwrap().frames[0].name, "base");
}

#[test]
fn xacro_read_as_plain_urdf_is_refused_naming_xacro() {
    let rel = "macros.urdf.xacro";
    let text = std::fs::read_to_string(data(rel)).unwrap();
    for e in [
        parse_urdf(&text, rel).unwrap_err(),
        parse_with(&text, rel, Format::Urdf, ParseOptions::default()).unwrap_err(),
    ] {
        assert_eq!(e.kind(), ErrorKind::Xacro, "{e}");
        assert!(e.detail().contains("<xacro:property> is xacro"), "{e}");
        assert_eq!(e.line(), Some(line_of(rel, "<xacro:property")), "{e}");
    }
    // Without the namespace declaration, the prefix is named.
    let undeclared = text.replace(" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"", "");
    let e = parse_urdf(&undeclared, rel).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Xacro, "{e}");
    assert!(e.detail().contains("xmlns:xacro"), "{e}");
    // Detected by extension or by the namespace, and expanded.
    assert_eq!(Format::detect(Path::new("a.urdf.xacro"), ""), Format::Xacro);
    assert_eq!(Format::detect(Path::new("a.urdf"), &text), Format::Xacro);
    assert_eq!(
        Format::detect(Path::new("a.urdf"), "<robot/>"),
        Format::Urdf
    );
    let expanded = parse_with(
        &text,
        &data(rel).display().to_string(),
        Format::Xacro,
        ParseOptions::default(),
    );
    assert_eq!(expanded.unwrap().model.dof(), 3);
    assert_eq!(load_model(data(rel)).unwrap().dof(), 3);
}

#[test]
fn plain_urdf_expands_to_itself() {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let mut seen = 0;
    for entry in std::fs::read_dir(&robots).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.display().to_string();
        let plain = parse_with(&text, &name, Format::Urdf, ParseOptions::default());
        let expanded = parse_with(&text, &name, Format::Xacro, ParseOptions::default());
        match (plain, expanded) {
            (Ok(a), Ok(b)) => assert_eq!(format!("{:?}", a.model), format!("{:?}", b.model)),
            (Err(a), Err(b)) => assert_eq!(a, b, "{name}"),
            (a, b) => panic!("{name}: {a:?} vs {b:?}"),
        }
        seen += 1;
    }
    assert!(seen >= 3, "{seen} URDF files under robots/");
    // An error of the URDF checks keeps its line through the expansion.
    let bad = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n\n<joint name=\"j\" \
               type=\"revolute\">\n<parent link=\"a\"/><child link=\"b\"/>\n<axis xyz=\"0 0 0\"/>\n\
               <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>";
    let a = parse_with(bad, "r.urdf", Format::Urdf, ParseOptions::default()).unwrap_err();
    let b = parse_with(bad, "r.urdf", Format::Xacro, ParseOptions::default()).unwrap_err();
    assert_eq!((a.kind(), a.line()), (ErrorKind::ZeroAxis, Some(5)));
    assert_eq!(a, b);
}

#[test]
fn packages_resolve_through_the_map_package_urls_and_ros_package_path() {
    let by_find = load("find.urdf.xacro", &packages()).unwrap();
    let by_url = load("package_url.urdf.xacro", &packages()).unwrap();
    assert_eq!(format!("{by_find:?}"), format!("{by_url:?}"));
    let by_dirname = load("dirname.urdf.xacro", &packages()).unwrap();
    assert_eq!(format!("{by_find:?}"), format!("{by_dirname:?}"));
    assert_eq!(by_find.dof(), 1);
    let e = load("find.urdf.xacro", &XacroOptions::default()).unwrap_err();
    assert!(e.detail().contains("unknown package `dynctl_parts`"), "{e}");
    assert!(e.detail().contains("--package dynctl_parts=DIR"), "{e}");
    // The CLI: `--package`, or ROS_PACKAGE_PATH (a directory holding the package).
    let cli = |args: &[&str], ros: Option<PathBuf>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"));
        c.arg("check").arg(data("find.urdf.xacro")).args(args);
        c.env_remove("ROS_PACKAGE_PATH")
            .env_remove("AMENT_PREFIX_PATH");
        if let Some(p) = ros {
            c.env("ROS_PACKAGE_PATH", p);
        }
        c.output().expect("run dynctl-codegen")
    };
    let dir = data("packages/dynctl_parts").display().to_string();
    let given = cli(&["--package", &format!("dynctl_parts={dir}")], None);
    assert!(
        given.status.success(),
        "{}",
        String::from_utf8_lossy(&given.stderr)
    );
    let searched = cli(&[], Some(data("packages")));
    assert!(
        searched.status.success(),
        "{}",
        String::from_utf8_lossy(&searched.stderr)
    );
    assert_eq!(given.stdout, searched.stdout);
    let missing = cli(&[], None);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("unknown package"));
}

#[test]
fn cli_xacro_args_choose_the_model() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .arg("check")
            .arg(data("args.urdf.xacro"))
            .args(args)
            .output()
            .expect("run dynctl-codegen");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(run(&[]).contains("dof: 1\n"));
    assert!(run(&["--xacro-arg", "double=true"]).contains("dof: 2\n"));
    let bad = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .args(["check", "x.urdf.xacro", "--xacro-arg", "novalue"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&bad.stderr).contains("expected NAME=VALUE"));
}

#[test]
fn files_read_are_reported() {
    let loaded = load_description(
        data("nested/main.urdf.xacro"),
        "nested/main.urdf.xacro",
        ParseOptions::default(),
        &packages(),
    )
    .unwrap();
    let names: Vec<String> = loaded
        .files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["main.urdf.xacro", "arm.xacro", "wrist.xacro", "wrist.yaml"]
    );
}

/// Expands the xacro `body` (inside a `<robot>` declaring the namespace) with `options`.
fn expand_text(body: &str, options: ParseOptions) -> Result<Model, Error> {
    let text = format!(
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n{body}\n</robot>"
    );
    parse_with(&text, "inline.urdf.xacro", Format::Xacro, options).map(|p| p.model)
}

#[test]
fn runaway_expansions_stop_with_an_error() {
    let strict = ParseOptions::default();
    // A macro calling itself without end: an error, not a stack overflow.
    let e = expand_text(
        "<xacro:macro name=\"m\" params=\"\"><a><xacro:m/></a></xacro:macro><xacro:m/>",
        strict,
    )
    .unwrap_err();
    assert!(e.detail().contains("nests deeper than"), "{e}");
    // Each of 40 macros calls the next twice: 2^40 calls, stopped by the node limit.
    let mut body =
        String::from("<xacro:macro name=\"m40\" params=\"\"><link name=\"x\"/></xacro:macro>");
    for k in 0..40 {
        body.push_str(&format!(
            "<xacro:macro name=\"m{k}\" params=\"\"><xacro:m{n}/><xacro:m{n}/></xacro:macro>",
            n = k + 1
        ));
    }
    body.push_str("<xacro:m0/>");
    let e = expand_text(&body, strict).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::LimitExceeded, "{e}");
    // A text that doubles 40 times: stopped by the byte limit.
    let mut body = String::from("<xacro:property name=\"p0\" value=\"abcd\"/>");
    for k in 1..=40 {
        body.push_str(&format!(
            "<xacro:property name=\"p{k}\" value=\"${{p{j}}}${{p{j}}}\"/>",
            j = k - 1
        ));
    }
    body.push_str("<link name=\"${p40}\"/>");
    let limits = dynctl_codegen::Limits {
        max_bytes: 1 << 20,
        ..dynctl_codegen::Limits::DEFAULT
    };
    let tight = ParseOptions {
        limits,
        ..ParseOptions::default()
    };
    let e = expand_text(&body, tight).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::LimitExceeded, "{e}");
    // Properties defined through one another 1000 deep, and in a circle.
    let mut body = String::from("<xacro:property name=\"q0\" value=\"1\"/>");
    for k in 1..1000 {
        body.push_str(&format!(
            "<xacro:property name=\"q{k}\" value=\"${{q{} + 1}}\"/>",
            k - 1
        ));
    }
    body.push_str("<link name=\"l${q999}\"/>");
    let e = expand_text(&body, strict).unwrap_err();
    assert!(e.detail().contains("deeper than 100"), "{e}");
    let e = expand_text(
        "<xacro:property name=\"a\" value=\"${b}\"/><xacro:property name=\"b\" value=\"${a}\"/>\
         <link name=\"${a}\"/>",
        strict,
    )
    .unwrap_err();
    assert!(
        e.detail()
            .contains("circular property definition: a -> b -> a"),
        "{e}"
    );
}

#[test]
fn block_and_scope_semantics_follow_xacro() {
    // A `*` block keeps its element, a `**` block gives its children; a property set with
    // scope="parent" inside a macro is seen by the caller; a macro body sees the caller's
    // properties (xacro's dynamic scope); an `xacro:attribute` sets its parent's attribute.
    let m = expand_text(
        r#"<xacro:macro name="j" params="n *o **c">
             <xacro:property name="made" value="${n}_done" scope="parent"/>
             <joint name="${n}"><xacro:insert_block name="o"/><xacro:insert_block name="c"/></joint>
           </xacro:macro>
           <link name="base"/><link name="tip"><inertial><mass value="1"/>
             <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
           <xacro:property name="t" value="continuous"/>
           <xacro:j n="hinge">
             <origin xyz="0 0 ${len('abc')}"/>
             <body><parent link="base"/><child link="tip"/>
               <xacro:attribute name="type" value="${t}"/><axis xyz="1 0 0"/></body>
           </xacro:j>
           <link name="${made}"/>"#,
        ParseOptions::default(),
    );
    // The attribute set in the `**` block's element does not reach the joint (it is dropped
    // with the block's own element), so the joint has no type: xacro's behaviour too.
    let e = m.unwrap_err();
    assert!(e.detail().contains("type"), "{e}");
    let m = expand_text(
        r#"<xacro:macro name="j" params="n *o **c">
             <xacro:property name="made" value="${n}_done" scope="parent"/>
             <joint name="${n}"><xacro:attribute name="type" value="${t}"/>
               <xacro:insert_block name="o"/><xacro:insert_block name="c"/></joint>
           </xacro:macro>
           <link name="base"/><link name="tip"><inertial><mass value="1"/>
             <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
           <xacro:property name="t" value="continuous"/>
           <xacro:j n="hinge">
             <origin xyz="0 0 ${len('abc')}"/>
             <body><parent link="base"/><child link="tip"/><axis xyz="1 0 0"/></body>
           </xacro:j>
           <link name="${made}"/><joint name="f" type="fixed"><parent link="tip"/>
             <child link="hinge_done"/></joint>"#,
        ParseOptions::default(),
    )
    .unwrap();
    assert_eq!(m.dof(), 1);
    assert_eq!(m.joints[0].name, "hinge");
    assert!((m.joints[0].placement.trans.0[2] - 3.0).abs() < 1e-15);
    assert!(m.frames.iter().any(|f| f.name == "hinge_done"));
}
