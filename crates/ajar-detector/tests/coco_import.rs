//! `coco_import` on the real sets in `../shared` (skipped where absent) and on small malformed
//! files written to a temporary folder.

use std::path::{Path, PathBuf};

use ajar_core::decode_rle;
use ajar_core::{FRONT_OF_UNKNOWN_TYPE, NOT_A_FRONT};
use ajar_detector::{import_coco, CategoryMap};

fn shared() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared")
}

const DOORDETECT_MAP: &str =
    "cabinet_door=front,handle=handle,door=not_a_front,refrigerator_door=not_a_front";

#[test]
fn real_dev_imports_whole() {
    let dir = shared().join("real-dev");
    if !dir.join("annotations.coco.json").is_file() {
        println!("skipped: ../shared/real-dev absent");
        return;
    }
    let began = std::time::Instant::now();
    let (dataset, summary) = import_coco(
        &dir.join("annotations.coco.json"),
        &dir.join("images"),
        &CategoryMap::default(),
    )
    .unwrap();
    println!(
        "real-dev imported in {:.2} s: {summary:?}",
        began.elapsed().as_secs_f64()
    );
    assert_eq!(summary.images, 33);
    assert_eq!(summary.fronts, 195);
    assert_eq!(summary.fronts_per_category["drawer"], 125);
    assert_eq!(summary.fronts_per_category["left_hinged"], 35);
    assert_eq!(summary.fronts_per_category["right_hinged"], 35);
    assert_eq!(summary.handle_orientations["horizontal"], 104);
    assert_eq!(summary.handle_orientations["vertical"], 54);
    assert_eq!(summary.handle_orientations["knob"], 37);
    assert_eq!(summary.fronts_with_mask, 195);
    assert_eq!(summary.fronts_with_handle, 195);
    assert_eq!(summary.images_without_fronts, 6);
    assert_eq!(summary.negatives, 0);
    assert_eq!(dataset.categories.len(), 3);
    assert!(dataset
        .images
        .iter()
        .all(|i| Path::new(&i.file_name).is_absolute() && i.depth_file.is_none()));
    // Masks come from the outline polygons: each within a few percent of the labelled area.
    for a in &dataset.annotations {
        let rle = a.segmentation.as_ref().unwrap();
        let pixels = decode_rle(rle, "mask")
            .unwrap()
            .iter()
            .filter(|&&m| m)
            .count();
        assert_eq!(pixels as f64, a.area);
    }
}

#[test]
fn doordetect_imports_with_the_map() {
    let dir = shared().join("real-train/doordetect");
    if !dir.join("annotations.coco.json").is_file() {
        println!("skipped: ../shared/real-train/doordetect absent");
        return;
    }
    let began = std::time::Instant::now();
    let map = CategoryMap::parse(DOORDETECT_MAP, "--map").unwrap();
    let (dataset, summary) = import_coco(
        &dir.join("annotations.coco.json"),
        &dir.join("images"),
        &map,
    )
    .unwrap();
    println!(
        "DoorDetect imported in {:.2} s: {summary:?}",
        began.elapsed().as_secs_f64()
    );
    assert_eq!(summary.images, 1198);
    assert_eq!(summary.fronts, 3779);
    assert_eq!(summary.fronts_per_category["front"], 3779);
    assert_eq!(summary.negatives, 1459);
    assert_eq!(summary.fronts_with_mask, 0);
    assert_eq!(summary.handle_boxes, 3897);
    assert_eq!(
        summary.handles_assigned + summary.handles_unassigned,
        summary.handle_boxes
    );
    assert_eq!(summary.fronts_with_handle, summary.handles_assigned);
    assert!(summary.handles_assigned > 0);
    let count = |id| {
        dataset
            .annotations
            .iter()
            .filter(|a| a.category_id == id)
            .count()
    };
    assert_eq!(
        (count(FRONT_OF_UNKNOWN_TYPE), count(NOT_A_FRONT)),
        (3779, 1459)
    );
    // Without the map the error says what to do.
    let err = import_coco(
        &dir.join("annotations.coco.json"),
        &dir.join("images"),
        &CategoryMap::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("cabinet_door") && err.contains("--map"),
        "{err}"
    );
}

/// A folder with a 16 x 12 PNG `a.png` and a COCO file built from `annotations` and
/// `categories` (JSON text).
struct Case {
    dir: PathBuf,
}

impl Case {
    fn new(name: &str) -> Case {
        let dir =
            std::env::temp_dir().join(format!("ajar-coco-import-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("images")).unwrap();
        ajar_image::write_png_rgb8(&dir.join("images/a.png"), 16, 12, &[90; 3 * 16 * 12]).unwrap();
        Case { dir }
    }

    fn run(&self, images: &str, annotations: &str, categories: &str) -> Result<usize, String> {
        let coco = self.dir.join("export.json");
        let text = format!(
            r#"{{"images": {images}, "annotations": {annotations}, "categories": {categories}}}"#
        );
        std::fs::write(&coco, text).unwrap();
        let map = CategoryMap::parse("handle=handle,sofa=ignore", "--map").unwrap();
        import_coco(&coco, &self.dir.join("images"), &map)
            .map(|(d, _)| d.annotations.len())
            .map_err(|e| e.to_string())
    }

    fn fails(&self, annotations: &str, categories: &str, expect: &[&str]) {
        self.fails_with(IMAGES, annotations, categories, expect);
    }

    fn fails_with(&self, images: &str, annotations: &str, categories: &str, expect: &[&str]) {
        let err = self.run(images, annotations, categories).unwrap_err();
        assert!(err.contains("export.json"), "{err}");
        for e in expect {
            assert!(err.contains(e), "expected {e:?} in: {err}");
        }
    }
}

impl Drop for Case {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

const IMAGES: &str = r#"[{"id": 1, "file_name": "a.png", "width": 16, "height": 12}]"#;
const CATEGORIES: &str = r#"[{"id": 1, "name": "drawer"}, {"id": 2, "name": "handle"}]"#;

fn annotation(extra: &str) -> String {
    format!(r#"[{{"id": 7, "image_id": 1, "category_id": 1, "bbox": [2, 2, 8, 6]{extra}}}]"#)
}

#[test]
fn malformed_coco_fails_naming_the_file_and_the_fault() {
    let case = Case::new("malformed");
    // A valid one first: box only, no keypoints.
    assert_eq!(case.run(IMAGES, &annotation(""), CATEGORIES), Ok(1));
    case.fails(
        &annotation(""),
        r#"[{"id": 1, "name": "drawer"}, {"id": 3, "name": "cupboard"}]"#,
        &["unknown categories", "cupboard", "--map"],
    );
    case.fails(
        &annotation(r#", "segmentation": [[2, 2, 10, 2]]"#),
        CATEGORIES,
        &["annotations[0] (id 7)", "polygon of 2 points", "at least 3"],
    );
    case.fails(
        &annotation(r#", "keypoints": [30, 5, 2]"#),
        CATEGORIES,
        &[
            "annotations[0] (id 7)",
            "keypoint [30, 5, 2]",
            "outside the 16x12 image",
        ],
    );
    case.fails_with(
        r#"[{"id": 1, "file_name": "gone.jpg", "width": 16, "height": 12}]"#,
        &annotation(""),
        CATEGORIES,
        &["images[0] (id 1)", "gone.jpg", "missing"],
    );
    case.fails(&annotation(""), "[]", &["no categories"]);
    case.fails(
        &annotation(""),
        r#"[{"id": 1, "name": "drawer"}, {"id": 1, "name": "handle"}]"#,
        &["category id 1 appears twice"],
    );
    case.fails(
        r#"[{"id": 7, "image_id": 1, "category_id": 1, "bbox": [10, 2, 9, 6]}]"#,
        CATEGORIES,
        &["bbox", "outside the 16x12 image by 3.0 px"],
    );
    case.fails(
        r#"[{"id": 7, "image_id": 2, "category_id": 1, "bbox": [2, 2, 8, 6]}]"#,
        CATEGORIES,
        &["image_id 2 is not an image"],
    );
    case.fails(
        r#"[{"id": 7, "image_id": 1, "category_id": 1, "bbox": [2, 2, 8, 6]},
            {"id": 7, "image_id": 1, "category_id": 1, "bbox": [2, 2, 8, 6]}]"#,
        CATEGORIES,
        &["annotations[1] (id 7)", "appears twice"],
    );
    case.fails_with(
        r#"[{"id": 1, "file_name": "a.png", "width": 16, "height": 12},
            {"id": 1, "file_name": "a.png", "width": 16, "height": 12}]"#,
        "[]",
        CATEGORIES,
        &["images[1] (id 1)", "appears twice"],
    );
    case.fails_with(
        r#"[{"id": 1, "file_name": "a.png", "width": 20, "height": 12}]"#,
        "[]",
        CATEGORIES,
        &["is 16x12", "say 20x12"],
    );
    case.fails(
        &annotation(r#", "attributes": {"handle_orientation": "diagonal"}"#),
        CATEGORIES,
        &["\"diagonal\" is not horizontal, vertical or knob"],
    );
}

#[test]
fn masks_handles_and_clipping_convert() {
    let case = Case::new("convert");
    // A 3 x 3 square at column 2, row 1 of the 16 x 12 image, three ways: polygon,
    // uncompressed RLE and pycocotools' compressed string of the same runs (column-major:
    // 2 columns + 1 row of zeros, 3 ones, 9 + 2 zeros, ...).
    let runs: Vec<u32> = {
        let mut mask = vec![false; 16 * 12];
        for y in 1..4 {
            for x in 2..5 {
                mask[y * 16 + x] = true;
            }
        }
        match ajar_core::encode_rle(&mask, 16, 12).counts {
            ajar_core::RleCounts::Runs(r) => r,
            _ => unreachable!(),
        }
    };
    assert_eq!(runs, vec![25, 3, 9, 3, 9, 3, 140]);
    // pycocotools' rleToString: five bits a character, low first, 0x20 = more follows, +48;
    // 25 = 0b11001 has the sign bit 0x10 set, so it takes a second character: "i0"; 3 -> "3";
    // 9 -> "9"; from the fourth run on, the difference to the run two before: 0, 0, 0 ->
    // "000"; 140 - 9 = 131 = 0b100_00011 -> "S4".
    let compressed = "i039000S4";
    let annotations = format!(
        r#"[
        {{"id": 1, "image_id": 1, "category_id": 1, "bbox": [2, 1, 3, 3],
          "segmentation": [[2, 1, 5, 1, 5, 4, 2, 4]]}},
        {{"id": 2, "image_id": 1, "category_id": 1, "bbox": [2, 1, 3, 3],
          "segmentation": {{"size": [12, 16], "counts": {runs:?}}}}},
        {{"id": 3, "image_id": 1, "category_id": 1, "bbox": [2, 1, 3, 3],
          "segmentation": {{"size": [12, 16], "counts": "{compressed}"}}}},
        {{"id": 4, "image_id": 1, "category_id": 1, "bbox": [10, 6, 7.5, 7],
          "segmentation": []}},
        {{"id": 5, "image_id": 1, "category_id": 2, "bbox": [12, 8, 3, 1]}},
        {{"id": 6, "image_id": 1, "category_id": 2, "bbox": [0, 0, 1, 1]}},
        {{"id": 8, "image_id": 1, "category_id": 3, "bbox": [0, 0, 2, 2]}}
    ]"#
    );
    let coco = case.dir.join("export.json");
    std::fs::write(
        &coco,
        format!(
            r#"{{"images": {IMAGES}, "annotations": {annotations}, "categories":
            [{{"id": 1, "name": "drawer"}}, {{"id": 2, "name": "knauf"}},
             {{"id": 3, "name": "sofa"}}]}}"#
        ),
    )
    .unwrap();
    let map = CategoryMap::parse("knauf=handle,sofa=ignore,tv=not_a_front", "--map").unwrap();
    let (dataset, summary) = import_coco(&coco, &case.dir.join("images"), &map).unwrap();
    assert_eq!(dataset.annotations.len(), 4);
    let masks: Vec<Vec<bool>> = dataset.annotations[..3]
        .iter()
        .map(|a| decode_rle(a.segmentation.as_ref().unwrap(), "m").unwrap())
        .collect();
    assert_eq!(masks[0], masks[1]);
    assert_eq!(masks[0], masks[2]);
    assert_eq!(dataset.annotations[0].area, 9.0);
    // The box overhanging by 1.5 px and 1 px is clipped; box only; it takes the handle box
    // whose centre (13.5, 8.5) it contains, a wide one: horizontal.
    let clipped = &dataset.annotations[3];
    assert_eq!(clipped.bbox, [10.0, 6.0, 6.0, 6.0]);
    assert!(clipped.segmentation.is_none());
    assert_eq!(clipped.area, 36.0);
    assert_eq!(clipped.handle(), Some([13.5, 8.5]));
    assert_eq!(
        clipped.handle_orientation,
        Some(ajar_core::HandleOrientation::Horizontal)
    );
    assert_eq!(summary.boxes_clipped, 1);
    // The handle at (0.5, 0.5) lies in no front.
    assert_eq!(
        (summary.handles_assigned, summary.handles_unassigned),
        (1, 1)
    );
    assert_eq!(summary.ignored, 1);
    assert_eq!(summary.unused_map_entries, vec!["tv".to_string()]);
    assert_eq!(dataset.categories.len(), 1);
}
